// ik.cpp — inverse kinematics by damped least squares with joint limits and seeded
// restarts (see ik.hpp). Room: ik; reads chain and kinematics only.
//
// One attempt is Levenberg-Marquardt on e(q) = [p* - p(q); log(R* R(q)^T)] (the position
// rows alone in Position mode), linearised as e(q + dq) ~ e(q) - J(q) dq with the base-frame
// geometric Jacobian: (J^T J + lambda I) dq = J^T e. A step is kept only if it lowers |e|^2
// (then lambda shrinks), else lambda grows; the joint limits are bounds: a joint at a limit
// that the step pushes outward is held for that step and the system solved again without
// it, and every step is clamped into the limits. An attempt ends when it reaches the target,
// when lambda grows past any use (a local minimum, often at a limit) or after
// max_iterations; the next starts at a random joint vector within the limits.
#include "ftforce/ik.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <string>

namespace ftforce {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Damping: lambda starts at 0.1 (in the units of J^T J, m^2 or 1: robots of about a metre),
// shrinks by 0.3 after a kept step, grows by 10 after a refused one. An attempt that does not
// halve its squared error within kStallWindow evaluations is heading for a local minimum (at
// a joint limit, or where J^T e = 0) and gives way to a restart (restarts only: the
// seed's attempt runs to max_iterations). The constants were chosen
// by the mean iterations per solve over the built-in robots (BENCHMARKS.md, IK).
constexpr double kLambdaStart = 0.1;
constexpr double kLambdaShrink = 0.3;
constexpr double kLambdaGrow = 10.0;
constexpr double kLambdaMin = 1e-12;
constexpr double kLambdaMax = 1e8;  // beyond it a step is too small to matter: a local minimum
constexpr int kStallWindow = 5;
constexpr double kStallRatio = 0.5;

std::int64_t now_ns(IkClock clock) noexcept {
  if (clock == IkClock::Cpu) {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
  }
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// splitmix64 (Steele, Lea, Flood 2014): a portable, fully specified stream, so restarts do
// not depend on the standard library's distributions.
std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

bool is_rotation(const Eigen::Matrix3d& r) noexcept {
  return r.allFinite() && (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
         r.determinant() > 0.0;
}

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument("IkOptions: " + field + " " + what);
}

}  // namespace

const char* to_string(IkMode mode) noexcept { return mode == IkMode::Pose ? "pose" : "position"; }

const char* to_string(IkStatus status) noexcept {
  switch (status) {
    case IkStatus::Ok: return "ok";
    case IkStatus::NotReached: return "not_reached";
    case IkStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

IkSolver::IkSolver(Chain chain, const IkOptions& options) : chain_(std::move(chain)), options_(options) {
  const IkOptions& o = options_;
  if (!(o.position_tolerance > 0.0) || !std::isfinite(o.position_tolerance)) {
    fail("position_tolerance", "must be finite and > 0");
  }
  if (!(o.orientation_tolerance > 0.0) || !std::isfinite(o.orientation_tolerance)) {
    fail("orientation_tolerance", "must be finite and > 0");
  }
  if (!(o.time_budget >= 0.0) || !(o.time_budget <= 1e6)) fail("time_budget", "must be in [0, 1e6] s");
  if (o.max_attempts < 0) fail("max_attempts", "must be >= 0");
  if (o.time_budget == 0.0 && o.max_attempts == 0) {
    fail("time_budget", "and max_attempts are both 0: a solve needs a time budget or a count of attempts");
  }
  if (o.max_iterations < 1) fail("max_iterations", "must be >= 1");
  if (o.clock != IkClock::Wall && o.clock != IkClock::Cpu) fail("clock", "is not Wall or Cpu");

  n_ = chain_.dof();
  rows_ = o.mode == IkMode::Pose ? 6 : 3;
  lo_.resize(n_);
  hi_.resize(n_);
  middle_.resize(n_);
  sample_lo_.resize(n_);
  sample_hi_.resize(n_);
  // The reach bound: the TCP's distance from joint 1's origin is at most the sum of every
  // fixed translation after it and of every prismatic joint's largest travel.
  const std::vector<Joint>& joints = chain_.joints();
  reach_centre_ = (chain_.base() * joints.front().before).translation();
  reach_ = chain_.tool().translation().norm();
  for (int i = 0; i < n_; ++i) {
    const Joint& joint = joints[static_cast<std::size_t>(i)];
    lo_[i] = joint.q_min;
    hi_[i] = joint.q_max;
    const bool both = std::isfinite(lo_[i]) && std::isfinite(hi_[i]);
    middle_[i] = both ? 0.5 * (lo_[i] + hi_[i]) : std::clamp(0.0, lo_[i], hi_[i]);
    // Restarts: within the limits, or a 2 pi wide window where a limit is infinite.
    double a = std::isfinite(lo_[i]) ? lo_[i] : std::min(-kPi, hi_[i] - 2 * kPi);
    double b = std::isfinite(hi_[i]) ? hi_[i] : std::max(kPi, lo_[i] + 2 * kPi);
    if (!std::isfinite(lo_[i]) && std::isfinite(hi_[i])) a = std::max(a, hi_[i] - 2 * kPi);
    if (!std::isfinite(hi_[i]) && std::isfinite(lo_[i])) b = std::min(b, lo_[i] + 2 * kPi);
    sample_lo_[i] = a;
    sample_hi_[i] = b;
    if (i > 0) reach_ += joint.before.translation().norm();
    reach_ += joint.after.translation().norm();
    if (joint.type == JointType::Prismatic) {
      reach_ += std::max(std::abs(lo_[i] + joint.offset), std::abs(hi_[i] + joint.offset));  // inf if unbounded
    }
  }
  seed_.setZero(n_);
  q_.setZero(n_);
  q_try_.setZero(n_);
  step_.setZero(n_);
  gradient_.setZero(n_);
  rhs_.setZero(n_);
  best_q_.setZero(n_);
  normal_.setZero(n_, n_);
  damped_.setZero(n_, n_);
  jacobian_.setZero(6, n_);
  // Factorised once here: Eigen's LLT leaves its info unset until compute(), and a solver
  // copied before its first solve (one per sweep thread) would copy that indeterminate value.
  llt_.compute(Square::Identity(n_, n_));
}

double IkSolver::uniform() noexcept {
  return static_cast<double>(splitmix64(stream_) >> 11) * 0x1.0p-53;
}

bool IkSolver::out_of_time() noexcept {
  if (!timed_) return false;
  // The thread's CPU clock is a system call (about a microsecond, an iteration's cost): it is
  // read every 16th check; the wall clock (vDSO, tens of nanoseconds) at every one.
  if (options_.clock == IkClock::Cpu && (++clock_checks_ & 15u) != 0) return false;
  if (now_ns(options_.clock) >= deadline_ns_) {
    budget_spent_ = true;
    return true;
  }
  return false;
}

bool IkSolver::reached(double position_error, double orientation_error) const noexcept {
  return position_error <= options_.position_tolerance &&
         (rows_ == 3 || orientation_error <= options_.orientation_tolerance);
}

double IkSolver::evaluate(const JointVector& q, Error& e, double& position_error, double& orientation_error) noexcept {
  forward_kinematics(chain_, q, fk_);
  ++iterations_;
  e.head<3>() = target_.translation() - fk_.tool.translation();
  position_error = e.head<3>().norm();
  if (rows_ == 3) {
    orientation_error = std::numeric_limits<double>::quiet_NaN();
    return position_error * position_error;
  }
  const Eigen::AngleAxisd turn(Eigen::Matrix3d(target_.linear() * fk_.tool.linear().transpose()));
  e.tail<3>() = turn.angle() * turn.axis();
  orientation_error = std::abs(turn.angle());
  return e.squaredNorm();
}

bool IkSolver::attempt() noexcept {
  double position = 0.0, orientation = 0.0;
  double cost = evaluate(q_, e_, position, orientation);
  const auto keep_best = [&] {
    if (cost < best_cost_) {
      best_cost_ = cost;
      best_q_ = q_;
      best_position_ = position;
      best_orientation_ = orientation;
    }
  };
  keep_best();
  double lambda = kLambdaStart;
  int evaluations = 1;
  std::uint32_t free_mask = 0;
  for (int i = 0; i < n_; ++i) free_mask |= ((held_ >> i) & 1u) ? 0u : (1u << i);
  const auto finish = [&](bool reached_target) {
    position_error_ = position;
    orientation_error_ = orientation;
    return reached_target;
  };
  double checkpoint = cost;
  int next_check = kStallWindow;
  while (true) {
    if (reached(position, orientation)) return finish(true);
    // The seed's attempt is patient (a seed near the answer, as along a path, should give
    // the answer near it); restarts are cheap and give way early.
    if (attempts_ > 1 && evaluations >= next_check) {
      if (cost > kStallRatio * checkpoint) return finish(false);
      checkpoint = cost;
      next_check = evaluations + kStallWindow;
    }
    if (evaluations >= options_.max_iterations || free_mask == 0 || out_of_time()) return finish(false);
    jacobian(chain_, fk_, Frame::Base, jacobian_);
    const auto j = jacobian_.topRows(rows_);
    normal_.noalias() = j.transpose() * j;
    gradient_.noalias() = j.transpose() * e_.head(rows_);
    bool accepted = false;
    while (!accepted) {
      // Solve over the free joints; a joint at a limit that the step pushes outward is held
      // for this step and the rest solved again (at most n passes).
      std::uint32_t active = free_mask;
      for (int pass = 0; pass <= n_; ++pass) {
        damped_ = normal_;
        damped_.diagonal().array() += lambda;
        rhs_ = gradient_;
        for (int i = 0; i < n_; ++i) {
          if ((active >> i) & 1u) continue;
          damped_.row(i).setZero();
          damped_.col(i).setZero();
          damped_(i, i) = 1.0;
          rhs_[i] = 0.0;
        }
        llt_.compute(damped_);
        step_ = llt_.solve(rhs_);
        std::uint32_t blocked = 0;
        for (int i = 0; i < n_; ++i) {
          if (!((active >> i) & 1u)) continue;
          if ((q_[i] <= lo_[i] && step_[i] < 0.0) || (q_[i] >= hi_[i] && step_[i] > 0.0)) blocked |= 1u << i;
        }
        if (blocked == 0) break;
        active &= ~blocked;
      }
      q_try_ = (q_ + step_).cwiseMax(lo_).cwiseMin(hi_);
      for (int i = 0; i < n_; ++i) {
        if (!((active >> i) & 1u)) q_try_[i] = q_[i];
      }
      if (q_try_ == q_) return finish(false);  // no joint can move: stuck
      double try_position = 0.0, try_orientation = 0.0;
      const double try_cost = evaluate(q_try_, e_try_, try_position, try_orientation);
      ++evaluations;
      if (try_cost < cost) {
        q_ = q_try_;
        e_ = e_try_;
        cost = try_cost;
        position = try_position;
        orientation = try_orientation;
        lambda = std::max(lambda * kLambdaShrink, kLambdaMin);
        keep_best();
        accepted = true;
      } else {
        lambda *= kLambdaGrow;
        if (lambda > kLambdaMax || evaluations >= options_.max_iterations || out_of_time()) return finish(false);
      }
    }
  }
}

void IkSolver::restart_point() noexcept {
  for (int i = 0; i < n_; ++i) {
    const double u = uniform();  // drawn for every joint, so the stream does not depend on `held`
    q_[i] = ((held_ >> i) & 1u) ? seed_[i] : sample_lo_[i] + u * (sample_hi_[i] - sample_lo_[i]);
  }
  q_ = q_.cwiseMax(lo_).cwiseMin(hi_);
}

bool IkSolver::begin(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed,
                     const FaultSet& held) noexcept {
  iterations_ = 0;
  attempts_ = 0;
  budget_spent_ = false;
  beyond_reach_ = false;
  best_cost_ = std::numeric_limits<double>::infinity();
  best_position_ = std::numeric_limits<double>::infinity();
  best_orientation_ = std::numeric_limits<double>::quiet_NaN();
  best_q_ = middle_;
  if (!target.translation().allFinite()) return false;
  if (rows_ == 6 && !is_rotation(target.linear())) return false;
  if (seed.size() != n_ || !seed.allFinite()) return false;
  if (!held.valid() || (n_ < 32 && (held.mask() >> n_) != 0)) return false;
  held_ = held.mask();
  for (int i = 0; i < n_; ++i) {
    if (((held_ >> i) & 1u) && (seed[i] < lo_[i] || seed[i] > hi_[i])) return false;
  }
  target_ = target;
  seed_ = seed.cwiseMax(lo_).cwiseMin(hi_);
  best_q_ = seed_;
  stream_ = options_.seed;
  timed_ = options_.time_budget > 0.0;
  clock_checks_ = 0;
  if (timed_) deadline_ns_ = now_ns(options_.clock) + static_cast<std::int64_t>(options_.time_budget * 1e9);
  beyond_reach_ = (target_.translation() - reach_centre_).norm() > reach_ + options_.position_tolerance;
  return true;
}

bool IkSolver::run_attempts() noexcept {
  q_ = seed_;
  while (true) {
    ++attempts_;
    if (attempt()) {
      // A reached q is the answer, whatever an earlier attempt's cost was.
      best_q_ = q_;
      best_position_ = position_error_;
      best_orientation_ = orientation_error_;
      return true;
    }
    // A target beyond reach, or nothing free to move: more attempts cannot help.
    if (beyond_reach_ || held_ == (n_ >= 32 ? ~0u : ((1u << n_) - 1u))) return false;
    if (budget_spent_ || (options_.max_attempts > 0 && attempts_ >= options_.max_attempts) || out_of_time()) {
      budget_spent_ = true;
      return false;
    }
    restart_point();
  }
}

void IkSolver::report(IkStatus status, IkResult& out) const noexcept {
  out.status = status;
  out.q = best_q_;
  out.position_error = best_position_;
  out.orientation_error = best_orientation_;
  out.iterations = iterations_;
  out.attempts = attempts_;
  out.budget_spent = budget_spent_;
  out.beyond_reach = beyond_reach_;
}

IkStatus IkSolver::solve(const Transform& target, IkResult& out) noexcept {
  return solve(target, middle_, FaultSet{}, out);
}

IkStatus IkSolver::solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed,
                         IkResult& out) noexcept {
  return solve(target, seed, FaultSet{}, out);
}

IkStatus IkSolver::solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, const FaultSet& held,
                         IkResult& out) noexcept {
  if (!begin(target, seed, held)) {
    report(IkStatus::InvalidInput, out);
    return out.status;
  }
  const IkStatus status = run_attempts() ? IkStatus::Ok : IkStatus::NotReached;
  report(status, out);
  return status;
}

int IkSolver::solve_distinct(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed,
                             const FaultSet& held, std::span<IkResult> out, double min_distance) noexcept {
  if (!begin(target, seed, held) || !(min_distance >= 0.0) || !std::isfinite(min_distance)) return -1;
  int found = 0;
  const int capacity = static_cast<int>(out.size());
  q_ = seed_;
  while (found < capacity) {
    ++attempts_;
    if (attempt()) {
      bool distinct = true;
      for (int k = 0; k < found && distinct; ++k) {
        distinct = (out[static_cast<std::size_t>(k)].q - q_).cwiseAbs().maxCoeff() > min_distance;
      }
      if (distinct) {
        best_q_ = q_;
        best_position_ = position_error_;
        best_orientation_ = orientation_error_;
        report(IkStatus::Ok, out[static_cast<std::size_t>(found)]);
        ++found;
      }
    }
    if (beyond_reach_ || held_ == (n_ >= 32 ? ~0u : ((1u << n_) - 1u))) break;
    if (budget_spent_ || (options_.max_attempts > 0 && attempts_ >= options_.max_attempts) || out_of_time()) {
      budget_spent_ = true;
      break;
    }
    restart_point();
  }
  return found;
}

}  // namespace ftforce
