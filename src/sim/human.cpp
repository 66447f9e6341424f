// src/sim/human.cpp — HumanModel (sim/human.hpp). Room: simulation layer, its human model.
#include "human.hpp"

#include <algorithm>
#include <cmath>

namespace ftforce::sim::detail {

HumanModel::HumanModel(const ForceTask& task, const TaskVector& force0, const TaskVector& min, const TaskVector& max,
                       const Human& settings, double fault_at, double timestep)
    : task_(task), settings_(settings), min_(min), max_(max), force0_(force0) {
  react_at_ = fault_at + settings.reaction_time;
  gain_ = settings.time_constant > 0.0 ? std::min(1.0, timestep / settings.time_constant) : 1.0;
  intent_ = force0;
  force_ = force0;
  wanted_ = force0;
}

void HumanModel::update(double t, const Eigen::Matrix<double, 6, 1>& motion, const Eigen::Matrix<double, 6, 1>& rate,
                        const TaskVector& target) noexcept {
  const bool reacting = t >= react_at_ - 1e-12;
  at_limit_ = 0;
  for (Eigen::Index i = 0; i < force_.size(); ++i) {
    const int row = static_cast<int>(task_.components[static_cast<std::size_t>(i)]);
    const bool moment = row >= 3;
    const double k = moment ? settings_.rotational_stiffness : settings_.stiffness;
    const double b = moment ? settings_.rotational_damping : settings_.damping;
    // The force loop: the spring force at the present pose follows the target.
    const double goal = std::clamp(reacting ? target[i] : force0_[i], min_[i], max_[i]);
    if (settings_.time_constant > 0.0) {
      intent_[i] += (goal - (intent_[i] - k * motion[row])) * gain_;
    } else {
      intent_[i] = goal + k * motion[row];
    }
    wanted_[i] = intent_[i] - k * motion[row] - b * rate[row];
    force_[i] = std::clamp(wanted_[i], min_[i], max_[i]);
    // At a limit within 1e-3 of it (relative above 1 N): reached, or clipped.
    const bool low = std::isfinite(min_[i]) && wanted_[i] <= min_[i] + 1e-3 * std::max(1.0, std::abs(min_[i]));
    const bool high = std::isfinite(max_[i]) && wanted_[i] >= max_[i] - 1e-3 * std::max(1.0, std::abs(max_[i]));
    if (low || high) at_limit_ |= 1u << i;
  }
}

}  // namespace ftforce::sim::detail
