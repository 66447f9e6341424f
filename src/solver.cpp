// solver.cpp — the solve path: state (kinematics, torques, P), the reduced Pk of a fault,
// and the three allocation strategies. Everything after construction is noexcept and
// allocation-free: buffers are fixed-capacity Eigen types held in the Solver.
#include "ftforce/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ftforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative size of rounding noise in the entries of P (a few hundred ulps).
constexpr double kNoiseFloor = 1e-13;

bool all_finite(const auto& v) noexcept { return v.allFinite(); }

bool no_nan(const auto& v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) return false;
  }
  return true;
}

// Tolerance for "inside a limit": relative to the size of the limit, so that values
// computed to rounding accuracy are not flagged.
double bound_tolerance(double bound) noexcept {
  return 1e-9 * (1.0 + (std::isfinite(bound) ? std::abs(bound) : 0.0));
}

// Pseudo-inverse from a thin SVD A = U S V^T: A^+ = V S^+ U^T, singular values at or
// below `threshold` (absolute) dropped. Returns the rank.
template <class Svd, class Out>
int pinv_from_svd(const Svd& svd, double threshold, Out& out) noexcept {
  const auto& s = svd.singularValues();
  const auto& u = svd.matrixU();
  const auto& v = svd.matrixV();
  out.setZero(v.rows(), u.rows());
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!(s[i] > threshold && s[i] > 0.0)) break;  // sorted decreasing
    const double inverse = 1.0 / s[i];
    for (Eigen::Index c = 0; c < u.rows(); ++c) {
      const double scaled = u(c, i) * inverse;
      for (Eigen::Index r = 0; r < v.rows(); ++r) out(r, c) += v(r, i) * scaled;
    }
    ++rank;
  }
  return rank;
}

}  // namespace

const char* to_string(Strategy strategy) noexcept {
  switch (strategy) {
    case Strategy::RobotFirst: return "robot_first";
    case Strategy::HumanFirst: return "human_first";
    case Strategy::Optimal: return "optimal";
  }
  return "?";
}

std::optional<Strategy> strategy_from_string(const char* name) noexcept {
  for (Strategy s : {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}) {
    if (std::strcmp(name, to_string(s)) == 0) return s;
  }
  return std::nullopt;
}

const char* to_string(Prefer prefer) noexcept { return prefer == Prefer::Robot ? "robot" : "human"; }

const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::Ok: return "ok";
    case Status::Degraded: return "degraded";
    case Status::IterationLimit: return "iteration_limit";
    case Status::InvalidInput: return "invalid_input";
    case Status::InfeasibleBeforeFault: return "infeasible_before_fault";
    case Status::NoState: return "no_state";
  }
  return "?";
}

Solver::Solver(Chain chain, const ForceTask& task, const SolverOptions& options)
    : chain_(std::move(chain)), task_(resolve_task(chain_, task)), options_(options) {
  n_ = chain_.dof();
  m_ = static_cast<int>(task_.components.size());
  nt_ = static_cast<int>(task_.joints.size());
  for (int i = 0; i < m_; ++i) rows_[static_cast<std::size_t>(i)] = static_cast<int>(task_.components[static_cast<std::size_t>(i)]);
  for (int i = 0; i < nt_; ++i) columns_[static_cast<std::size_t>(i)] = task_.joints[static_cast<std::size_t>(i)];

  torque_min_.setConstant(nt_, -kInf);
  torque_max_.setConstant(nt_, kInf);
  if (!options_.no_torque_limits) {
    const bool custom = options_.torque_min.size() > 0 || options_.torque_max.size() > 0;
    if (custom) {
      if (options_.torque_min.size() != nt_ || options_.torque_max.size() != nt_) {
        throw std::invalid_argument("torque_limit: min and max need " + std::to_string(nt_) +
                                    " values each (one per task joint)");
      }
      for (int i = 0; i < nt_; ++i) {
        const double lo = options_.torque_min[i], hi = options_.torque_max[i];
        if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
          throw std::invalid_argument("torque_limit: joint " + std::to_string(columns_[static_cast<std::size_t>(i)] + 1) +
                                      " has min > max or NaN");
        }
      }
      torque_min_ = options_.torque_min;
      torque_max_ = options_.torque_max;
    } else {
      for (int i = 0; i < nt_; ++i) {
        const Joint& joint = chain_.joint(columns_[static_cast<std::size_t>(i)]);
        torque_min_[i] = joint.torque_min;
        torque_max_[i] = joint.torque_max;
      }
    }
  }
  if (!(options_.jump_tolerance > 0.0)) throw std::invalid_argument("jump_tolerance: must be > 0");
  motor_bounded_ = options_.gravity && chain_.has_inertials();
  gravity_.setZero(nt_);
  // Size every buffer once, here, so that the solve path never has to.
  jacobian_.setZero(6, n_);
  j_task_t_.setZero(m_, nt_);
  p_.setZero(m_, nt_);
  pk_.setZero(m_, nt_);
  pk_pinv_.setZero(nt_, m_);
  tau_.setZero(nt_);
  svd_ = Eigen::JacobiSVD<TaskMatrix>(m_, nt_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd_k_ = Eigen::JacobiSVD<TaskMatrix>(m_, nt_, Eigen::ComputeThinU | Eigen::ComputeThinV);
}

Status Solver::set_state(const Cooperation& in) noexcept {
  has_state_ = false;
  if (in.q.size() != n_ || !all_finite(in.q)) return Status::InvalidInput;
  if (in.human_force.size() != m_ || !all_finite(in.human_force)) return Status::InvalidInput;
  if (in.human_min.size() != m_ || in.human_max.size() != m_) return Status::InvalidInput;
  if (!no_nan(in.human_min) || !no_nan(in.human_max)) return Status::InvalidInput;
  for (int i = 0; i < m_; ++i) {
    if (in.human_min[i] > in.human_max[i]) return Status::InvalidInput;
  }
  const bool from_force = in.manipulator_force.size() > 0;
  if (from_force) {
    if (in.manipulator_force.size() != m_ || !all_finite(in.manipulator_force)) return Status::InvalidInput;
  } else if (in.torque.size() != nt_ || !all_finite(in.torque)) {
    return Status::InvalidInput;
  }

  forward_kinematics(chain_, in.q, fk_);
  ftforce::jacobian(chain_, fk_, task_.frame, jacobian_);
  for (int r = 0; r < m_; ++r) {
    for (int c = 0; c < nt_; ++c) {
      j_task_t_(r, c) = jacobian_(rows_[static_cast<std::size_t>(r)], columns_[static_cast<std::size_t>(c)]);
    }
  }
  // J_task = U S V^T, so J_task^T = V S U^T and P = pinv(J_task^T) = U S^+ V^T.
  svd_.compute(j_task_t_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  {
    // pinv_from_svd builds V S^+ U^T of the matrix it was given (J_task): that is P^T.
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxTask> pt;
    const auto& sv = svd_.singularValues();
    rank_ = pinv_from_svd(svd_, sv.size() > 0 ? task_.rank_tolerance * sv[0] : 0.0, pt);
    p_ = pt.transpose();
    // The largest singular value of P is 1 / (smallest kept one of J_task): the scale of
    // the rounding noise in P's entries, which the reduced Pk must not count as rank.
    p_scale_ = rank_ > 0 ? 1.0 / sv[rank_ - 1] : 0.0;
  }
  if (from_force) {
    tau_.noalias() = j_task_t_.transpose() * in.manipulator_force;
  } else {
    tau_ = in.torque;
  }
  manipulator_force_.noalias() = p_ * tau_;
  human_force_ = in.human_force;
  human_min_ = in.human_min;
  human_max_ = in.human_max;
  task_force_ = manipulator_force_ + human_force_;

  if (motor_bounded_) {
    JointVector g;
    ftforce::gravity_torque(chain_, fk_, g);
    for (int i = 0; i < nt_; ++i) gravity_[i] = g[columns_[static_cast<std::size_t>(i)]];
  } else {
    gravity_.setZero(nt_);
  }
  // The human must be within the limit before the fault, or no strategy can keep it there.
  for (int i = 0; i < m_; ++i) {
    if (human_force_[i] < human_min_[i] - bound_tolerance(human_min_[i]) ||
        human_force_[i] > human_max_[i] + bound_tolerance(human_max_[i])) {
      return Status::InfeasibleBeforeFault;
    }
  }
  // Motor torques outside their limits before the fault make the optimal problem
  // infeasible; the paper's strategies ignore limits and still answer.
  prefault_torque_violation_ = 0;
  for (int c = 0; c < nt_; ++c) {
    const double motor = gravity_[c] + tau_[c];
    if (motor < torque_min_[c] - bound_tolerance(torque_min_[c]) ||
        motor > torque_max_[c] + bound_tolerance(torque_max_[c])) {
      prefault_torque_violation_ |= 1u << c;
    }
  }
  has_state_ = true;  // the warm start survives: the active set stays a good first guess
  return Status::Ok;
}

int Solver::reduce(std::uint32_t locked_task_mask) noexcept {
  h_ = 0;
  for (int c = 0; c < nt_; ++c) {
    if (((locked_task_mask >> c) & 1u) == 0) healthy_[static_cast<std::size_t>(h_++)] = c;
  }
  pk_.resize(m_, h_);
  for (int k = 0; k < h_; ++k) pk_.col(k) = p_.col(healthy_[static_cast<std::size_t>(k)]);
  if (h_ == 0) {
    pk_pinv_.resize(0, m_);
    return 0;
  }
  svd_k_.compute(pk_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  // Relative to Pk's own largest singular value, as for P; and never below the noise floor
  // of P's entries, so that a fault which leaves only rounding noise has rank 0.
  const auto& sv = svd_k_.singularValues();
  const double threshold = std::max(task_.rank_tolerance * (sv.size() > 0 ? sv[0] : 0.0), kNoiseFloor * p_scale_);
  return pinv_from_svd(svd_k_, threshold, pk_pinv_);
}

Status Solver::solve(const Cooperation& in, const FaultSet& faults, Strategy strategy, Result& out) noexcept {
  const Status s = set_state(in);
  if (s != Status::Ok) {
    out = Result{};
    out.status = s;
    out.strategy = strategy;
    out.faults = faults;
    return s;
  }
  return solve(faults, strategy, out);
}

Status Solver::solve(const FaultSet& faults, Strategy strategy, Result& out) noexcept {
  out.strategy = strategy;
  out.faults = faults;
  out.iterations = 0;
  out.status = Status::Ok;
  out.human_active = out.torque_active = out.torque_violation = out.human_saturated = 0;
  out.motor_torque_bounded = motor_bounded_;
  if (!has_state_) return out.status = Status::NoState;
  if (!faults.valid() || strategy < Strategy::RobotFirst || strategy > Strategy::Optimal) {
    return out.status = Status::InvalidInput;
  }
  // Locked joints are chain joints; each must be one of the task's force joints.
  std::uint32_t locked = 0;
  std::uint32_t remaining = faults.mask();
  for (int c = 0; c < nt_; ++c) {
    const std::uint32_t bit = 1u << columns_[static_cast<std::size_t>(c)];
    if (remaining & bit) {
      locked |= 1u << c;
      remaining &= ~bit;
    }
  }
  if (remaining != 0) return out.status = Status::InvalidInput;
  out.locked = locked;
  out.rank_after = reduce(locked);

  // dF0 = Pk tau - P tau = -P_k tau_k: the locked joints' share is lost.
  jump0_.setZero(m_);
  for (int c = 0; c < nt_; ++c) {
    if ((locked >> c) & 1u) jump0_.noalias() -= p_.col(c) * tau_[c];
  }
  out.jump_at_fault = jump0_;

  if (strategy == Strategy::Optimal) {
    optimal_strategy(out);
  } else {
    paper_strategy(strategy, out);
  }
  return out.status;
}

void Solver::paper_strategy(Strategy strategy, Result& out) noexcept {
  // Healthy-joint change U (h) and human total force hF' (m), then finish() derives the rest.
  TaskJointVector u(h_);
  TaskVector human(m_);
  TaskVector wanted(m_);  // the human total each strategy asks for, before the limit
  if (strategy == Strategy::RobotFirst) {
    // Eq. (34): U = -pinv(Pk) dF0; Eq. (35): residual r = (I - Pk pinv(Pk)) dF0;
    // Eq. (36) with its sign corrected: the human adds -r, within the limit.
    u.noalias() = -(pk_pinv_ * jump0_);
    TaskVector residual = jump0_;
    residual.noalias() += pk_ * u;
    wanted = human_force_ - residual;
    human = wanted.cwiseMax(human_min_).cwiseMin(human_max_);
  } else {
    // Eq. (39): the human takes -dF0 within the limit (the saturated change, which is what
    // Eqs. (40)-(42) mean); Eq. (41): the healthy joints take what remains by least squares.
    wanted = human_force_ - jump0_;
    human = wanted.cwiseMax(human_min_).cwiseMin(human_max_);
    TaskVector remaining = jump0_ + (human - human_force_);
    u.noalias() = -(pk_pinv_ * remaining);
  }
  for (int i = 0; i < m_; ++i) {
    if (wanted[i] < human_min_[i] - bound_tolerance(human_min_[i]) ||
        wanted[i] > human_max_[i] + bound_tolerance(human_max_[i])) {
      out.human_saturated |= 1u << i;
    }
  }
  out.torque_change.setZero(nt_);
  for (int k = 0; k < h_; ++k) out.torque_change[healthy_[static_cast<std::size_t>(k)]] = u[k];
  out.human_force = human;
  finish(out);
}

void Solver::optimal_strategy(Result& out) noexcept {
  // Eq. (32) under the limits: x = [U (h healthy joints); dh (m)], minimise
  // ||[Pk I] x + dF0||^2 with box bounds, then break ties lexicographically (each stage keeps
  // the previous stages' optimum as an equality and minimises the next objective).
  if (prefault_torque_violation_ != 0) {
    out.torque_violation = prefault_torque_violation_;
    out.status = Status::InfeasibleBeforeFault;
    return;
  }
  const int nv = h_ + m_;
  bvls::Problem& pb = problem_;
  // Variables are scaled to unit columns, x = scale .* y: P's columns can be 1e5 times the
  // human's unit columns, and unscaled multipliers would then be judged on the wrong scale.
  // A column that is only rounding noise of P (a joint whose torque cannot move the task
  // force, e.g. a wrist axis through the tool origin in a force-only task) is not scaled up:
  // that joint's change is fixed at zero below, instead of being taken for an actuator.
  scale_.setOnes(nv);
  std::uint32_t powerless = 0;
  for (int k = 0; k < h_; ++k) {
    const double norm = pk_.col(k).norm();
    if (norm > kNoiseFloor * p_scale_) {
      scale_[k] = 1.0 / norm;
    } else {
      powerless |= 1u << k;
    }
  }
  pb.C.setZero(m_, nv);
  for (int k = 0; k < h_; ++k) pb.C.col(k) = pk_.col(k) * scale_[k];
  pb.C.rightCols(m_).setIdentity();
  pb.d = -jump0_;
  pb.E.resize(0, nv);
  pb.f.resize(0);
  pb.lo.resize(nv);
  pb.hi.resize(nv);
  for (int k = 0; k < h_; ++k) {
    const int c = healthy_[static_cast<std::size_t>(k)];
    const double motor = gravity_[c] + tau_[c];  // pre-fault, within limits (checked in set_state)
    pb.lo[k] = std::min(torque_min_[c] - motor, 0.0) / scale_[k];
    pb.hi[k] = std::max(torque_max_[c] - motor, 0.0) / scale_[k];
    if ((powerless >> k) & 1u) pb.lo[k] = pb.hi[k] = 0.0;
  }
  for (int i = 0; i < m_; ++i) {
    pb.lo[h_ + i] = std::min(human_min_[i] - human_force_[i], 0.0);
    pb.hi[h_ + i] = std::max(human_max_[i] - human_force_[i], 0.0);
  }
  const int cap = options_.max_iterations > 0 ? options_.max_iterations : -1;  // -1: bvls default
  const bool warm = warm_valid_ && warm_mask_ == out.locked;
  bvls::Status s = bvls::solve_box(pb, warm ? warm_.data() : nullptr, bvls_ws_, bvls_result_, cap);
  int iterations = bvls_result_.iterations;
  bool capped = s == bvls::Status::IterationLimit;
  if (static_cast<int>(s) < 0) {
    out.status = Status::InvalidInput;
    return;
  }
  warm_ = bvls_result_.active;
  warm_mask_ = out.locked;
  warm_valid_ = true;

  // Stage 2 and 3: the stage-1 optimum A y = A y1 becomes an equality constraint.
  pb.E = pb.C;
  pb.f.noalias() = pb.C * bvls_result_.x;
  // A variable held at a bound with a nonzero multiplier sits at that bound in every
  // minimiser (the gradient A^T dF is the same for all of them), so it is fixed there:
  // exact, and it keeps later stages from drifting along near-null directions of A.
  // Rounding in the residual is about eps (|d| + |A| |y|); the columns of A are unit.
  const double multiplier_tol = 1e-9 * (1.0 + pb.d.norm() + pb.C.norm() * bvls_result_.x.norm());
  for (int j = 0; j < nv; ++j) {
    const bvls::Bound held = bvls_result_.active[static_cast<std::size_t>(j)];
    if ((held == bvls::Bound::Lower || held == bvls::Bound::Upper) &&
        std::abs(bvls_result_.multipliers[j]) > multiplier_tol) {
      pb.lo[j] = pb.hi[j] = bvls_result_.x[j];
    }
  }
  // Who gives way first: prefer robot = least human change, prefer human = least torque change.
  const bool human_first_stage = options_.prefer == Prefer::Robot;
  for (int stage = 0; stage < 2; ++stage) {
    const bool minimise_human = (stage == 0) == human_first_stage;
    const int begin = minimise_human ? h_ : 0;
    const int size = minimise_human ? m_ : h_;
    if (size == 0) continue;
    x_stage_ = bvls_result_.x;
    if (stage == 1) {
      // Fix what stage 2 chose: the other block, exactly at its minimiser.
      const int fixed_begin = minimise_human ? 0 : h_;
      const int fixed_size = minimise_human ? h_ : m_;
      for (int j = fixed_begin; j < fixed_begin + fixed_size; ++j) pb.lo[j] = pb.hi[j] = x_stage_[j];
    }
    // The objective is the unscaled change: ||scale .* y|| over the block.
    pb.C.setZero(size, nv);
    for (int j = 0; j < size; ++j) pb.C(j, begin + j) = scale_[begin + j];
    pb.d.setZero(size);
    s = bvls::solve(pb, x_stage_, bvls_result_.active.data(), bvls_ws_, bvls_result_, cap);
    iterations += bvls_result_.iterations;
    capped = capped || s == bvls::Status::IterationLimit;
    if (static_cast<int>(s) < 0) {
      // Cannot happen for a feasible start; keep the stage-1 answer rather than none.
      bvls_result_.x = x_stage_;
      break;
    }
  }
  bvls_result_.x.array() *= scale_.array();  // back to x = [U; dh]
  const bvls::Vector& x = bvls_result_.x;
  out.iterations = iterations;
  out.torque_change.setZero(nt_);
  for (int k = 0; k < h_; ++k) out.torque_change[healthy_[static_cast<std::size_t>(k)]] = x[k];
  out.human_force = human_force_ + x.tail(m_);
  out.status = capped ? Status::IterationLimit : Status::Ok;
  finish(out);
  // Which variables sit on a bound (against the original, unfixed bounds).
  for (int k = 0; k < h_; ++k) {
    const int c = healthy_[static_cast<std::size_t>(k)];
    const double motor = gravity_[c] + out.torque[c];
    if (std::abs(motor - torque_min_[c]) <= bound_tolerance(torque_min_[c]) ||
        std::abs(motor - torque_max_[c]) <= bound_tolerance(torque_max_[c])) {
      out.torque_active |= 1u << c;
    }
  }
  const double jump_tol = options_.jump_tolerance * (1.0 + task_force_.norm() + out.jump_at_fault.norm());
  for (int i = 0; i < m_; ++i) {
    if (std::abs(out.human_force[i] - human_min_[i]) <= bound_tolerance(human_min_[i]) ||
        std::abs(out.human_force[i] - human_max_[i]) <= bound_tolerance(human_max_[i])) {
      out.human_active |= 1u << i;
      // At the limit and still short in that component: the human would give more.
      if (std::abs(out.final_jump[i]) > jump_tol) out.human_saturated |= 1u << i;
    }
  }
}

void Solver::finish(Result& out) noexcept {
  out.torque = tau_ + out.torque_change;
  out.human_change = out.human_force - human_force_;
  // Pk (tau + U): only the healthy columns contribute.
  out.manipulator_force.setZero(m_);
  for (int k = 0; k < h_; ++k) {
    const int c = healthy_[static_cast<std::size_t>(k)];
    out.manipulator_force.noalias() += p_.col(c) * out.torque[c];
  }
  out.final_jump = out.manipulator_force + out.human_force - task_force_;
  out.final_jump_norm = out.final_jump.norm();
  for (int c = 0; c < nt_; ++c) {
    const double motor = gravity_[c] + out.torque[c];
    if (motor < torque_min_[c] - bound_tolerance(torque_min_[c]) ||
        motor > torque_max_[c] + bound_tolerance(torque_max_[c])) {
      out.torque_violation |= 1u << c;
    }
  }
  const double scale = 1.0 + task_force_.norm() + out.jump_at_fault.norm();
  if (out.status != Status::IterationLimit) {
    out.status = out.final_jump_norm <= options_.jump_tolerance * scale ? Status::Ok : Status::Degraded;
  }
}

}  // namespace ftforce
