// src/sim/fault_controller.cpp — FaultController (ftforce/fault_controller.hpp): the motor
// torques before and after a detected fault, with the real-time Solver in the loop.
// Room: simulation layer, its controller. The constructor allocates and throws; detect(),
// update() and reset() are noexcept and work on fixed-size members only (no heap: the
// Solver's contract, and tests/test_simulation.cpp counts it over 10^5 steps).
#include "ftforce/fault_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftforce {
namespace {

bool finite_gain(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

FaultController::FaultController(const Chain& chain, const ForceTask& task, const SolverOptions& options,
                                 const Cooperation& before, const FaultControllerSettings& settings)
    : chain_(chain),
      task_([&] {
        ForceTask t = resolve_task(chain, task);
        if (std::isfinite(settings.rank_tolerance) && settings.rank_tolerance > t.rank_tolerance) {
          t.rank_tolerance = settings.rank_tolerance;
        }
        return t;
      }()),
      settings_(settings),
      solver_(chain, task_, [&] {
        // The dead motor's weight share is part of the lost torque: the Solver is given
        // tau + G as the task torques and bounds them directly.
        SolverOptions o = options;
        if (settings.weight_lost && settings.gravity && settings.gravity_compensation) o.gravity = false;
        return o;
      }()) {
  if (!(std::isfinite(settings.ramp) && settings.ramp >= 0.0)) {
    throw std::invalid_argument("FaultController: ramp must be >= 0 s and finite");
  }
  if (settings.solve_every < 1) throw std::invalid_argument("FaultController: solve_every must be >= 1");
  if (!finite_gain(settings.null_stiffness) || !finite_gain(settings.null_damping) ||
      !finite_gain(settings.hold_stiffness)) {
    throw std::invalid_argument("FaultController: the null-space and hold gains must be >= 0 and finite");
  }
  if (!(settings.rank_tolerance >= 0.0) || !(settings.rank_tolerance < 1.0)) {
    throw std::invalid_argument("FaultController: rank_tolerance must lie in [0, 1)");
  }
  if (settings.null_space < -1 || settings.null_space > 1) {
    throw std::invalid_argument("FaultController: null_space must be -1 (auto), 0 (off) or 1 (on)");
  }
  n_ = chain_.dof();
  m_ = static_cast<int>(task_.components.size());
  nt_ = static_cast<int>(task_.joints.size());
  gravity_model_ = settings.gravity && settings.gravity_compensation;
  if (gravity_model_ && !chain_.has_inertials()) {
    throw std::invalid_argument("FaultController: gravity compensation needs the chain's inertials (robot '" +
                                chain_.name() + "' has none for some links)");
  }
  task_index_.fill(-1);
  for (int i = 0; i < nt_; ++i) task_index_[static_cast<std::size_t>(task_.joints[static_cast<std::size_t>(i)])] = i;

  const Status st = solver_.set_state(before);
  if (static_cast<int>(st) < 0) {
    throw std::invalid_argument(std::string("FaultController: the state before the fault has no answer: ") +
                                to_string(st));
  }
  q0_ = before.q;
  tau_ = solver_.torque();
  human0_ = solver_.human_force();
  redundant_ = solver_.rank() < nt_;
  null_space_ = settings.null_space < 0 ? redundant_ : settings.null_space == 1;

  control_state_ = before;
  control_state_.manipulator_force.resize(0);
  control_state_.torque = tau_;
  gravity_.setZero(n_);
  if (gravity_model_) {
    forward_kinematics(chain_, q0_, fk_);
    gravity_torque(chain_, fk_, gravity_);
    if (settings.weight_lost) {
      for (int i = 0; i < nt_; ++i) control_state_.torque[i] += gravity_[task_.joints[static_cast<std::size_t>(i)]];
    }
  }
  // Every buffer at its size, so that no step resizes one.
  j_task_.setZero(m_, nt_);
  projector_.setIdentity(nt_, nt_);
  e_.setZero(nt_);
  stab_.setZero(nt_);
  reset();
}

void FaultController::reset() noexcept {
  detected_ = false;
  faults_ = FaultSet{};
  detected_at_ = 0.0;
  compensating_steps_ = 0;
  u_.setZero(nt_);
  human_target_ = human0_;
  result_ = Result{};
  worst_ = 0;
  solver_.forget_warm_starts();
}

Status FaultController::detect(const FaultSet& faults, double t) noexcept {
  if (!std::isfinite(t) || faults.empty() || !faults.valid()) return Status::InvalidInput;
  for (int j = 0; j < kMaxDof; ++j) {
    if (faults.contains(j) && (j >= n_ || task_index_[static_cast<std::size_t>(j)] < 0)) return Status::InvalidInput;
  }
  detected_ = true;
  faults_ = faults;
  detected_at_ = t;
  compensating_steps_ = 0;
  return Status::Ok;
}

Status FaultController::update(const ControlInput& in, ControlOutput& out) noexcept {
  if (in.q.size() != n_ || in.qd.size() != n_ || !in.q.allFinite() || !in.qd.allFinite() || !std::isfinite(in.t)) {
    return Status::InvalidInput;
  }
  if (gravity_model_ || null_space_) forward_kinematics(chain_, in.q, fk_);
  if (gravity_model_) {
    gravity_torque(chain_, fk_, gravity_);
  } else {
    gravity_.setZero(n_);
  }

  out.compensating = detected_ && in.t >= detected_at_ - 1e-12;
  out.solved = false;
  out.status = Status::Ok;
  if (out.compensating && compensating_steps_++ % settings_.solve_every == 0) {
    control_state_.q = in.q;
    Status st = solver_.set_state(control_state_);
    Result answer;
    if (static_cast<int>(st) >= 0) st = solver_.solve(faults_, settings_.strategy, answer);
    const int code = static_cast<int>(st);
    if (code < 0) {
      worst_ = std::min(worst_, code);
    } else {
      if (worst_ >= 0) worst_ = std::max(worst_, code);
      result_ = answer;
      u_ = answer.torque_change;
      human_target_ = answer.human_force;
    }
    out.solved = true;
    out.status = st;
  }
  out.ramp = !out.compensating ? 0.0
             : settings_.ramp > 0.0 ? std::min(1.0, (in.t - detected_at_) / settings_.ramp)
                                    : 1.0;
  out.ramp = std::max(0.0, out.ramp);

  // Null-space stabilisation: joint stiffness and damping projected onto the null space of
  // the task Jacobian (all task joints) at the measured pose; orthogonal to the range of
  // J^T, so before the fault it adds no task force.
  if (null_space_) {
    jacobian(chain_, fk_, task_.frame, jacobian_);
    for (int r = 0; r < m_; ++r) {
      const int row = static_cast<int>(task_.components[static_cast<std::size_t>(r)]);
      for (int c = 0; c < nt_; ++c) j_task_(r, c) = jacobian_(row, task_.joints[static_cast<std::size_t>(c)]);
    }
    svd_.compute(j_task_, Eigen::ComputeThinV);
    const auto& sv = svd_.singularValues();
    projector_.setIdentity(nt_, nt_);
    for (Eigen::Index k = 0; k < sv.size(); ++k) {
      if (sv[k] > task_.rank_tolerance * sv[0]) projector_.noalias() -= svd_.matrixV().col(k) * svd_.matrixV().col(k).transpose();
    }
    for (int c = 0; c < nt_; ++c) {
      const int j = task_.joints[static_cast<std::size_t>(c)];
      e_[c] = settings_.null_stiffness * (in.q[j] - q0_[j]) + settings_.null_damping * in.qd[j];
    }
    stab_.noalias() = -projector_ * e_;
  } else {
    stab_.setZero(nt_);
  }

  out.torque.resize(n_);
  out.gravity = gravity_;
  for (int j = 0; j < n_; ++j) {
    const int ti = task_index_[static_cast<std::size_t>(j)];
    if (ti < 0) {
      out.torque[j] = gravity_[j] - settings_.hold_stiffness * (in.q[j] - q0_[j]);
    } else if (out.compensating && faults_.contains(j)) {
      out.torque[j] = gravity_[j] + tau_[ti];
    } else {
      out.torque[j] = gravity_[j] + tau_[ti] + out.ramp * u_[ti] + stab_[ti];
    }
  }
  out.human_target = human_target_;
  return out.solved ? out.status : Status::Ok;
}

}  // namespace ftforce
