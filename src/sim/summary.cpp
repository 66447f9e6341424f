// src/sim/summary.cpp — SummaryAccumulator (sim/summary.hpp).
// Room: simulation layer, its summary.
#include "summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftforce::sim::detail {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

SummaryAccumulator::SummaryAccumulator(const ForceTask& task, const TaskVector& weights, std::size_t steps,
                                       double fault_at, double detect_at)
    : fault_at_(fault_at), detect_at_(detect_at) {
  m_ = static_cast<int>(task.components.size());
  for (int i = 0; i < m_; ++i) {
    moment_[static_cast<std::size_t>(i)] = static_cast<int>(task.components[static_cast<std::size_t>(i)]) >= 3;
    has_moments_ = has_moments_ || moment_[static_cast<std::size_t>(i)];
  }
  weights_ = weights.size() == m_ ? weights : TaskVector(TaskVector::Ones(m_));
  weighted_ = (weights_.array() != 1.0).any();
  before_.setZero(m_);
  at_detection_.setZero(m_);
  last_.setZero(m_);
  human_peak_.setZero(m_);
  boxes_.reserve(std::min(steps, kMaxBoxes));
}

void SummaryAccumulator::add(double t, const TaskVector& force, const TaskVector& human, const JointVector& lock) noexcept {
  const bool after_fault = t >= fault_at_ - 1e-12;
  if (!after_fault || count_ == 0) before_ = force;
  if (t < detect_at_ - 1e-12 || count_ == 0) at_detection_ = force;
  ++count_;
  last_ = force;
  last_t_ = t;
  if (after_fault) {
    const TaskVector jump = force - before_;
    double f2 = 0.0, m2 = 0.0;
    for (int i = 0; i < m_; ++i) (moment_[static_cast<std::size_t>(i)] ? m2 : f2) += jump[i] * jump[i];
    peak_force_ = std::max(peak_force_, std::sqrt(f2));
    peak_moment_ = std::max(peak_moment_, std::sqrt(m2));
    if (weighted_) peak_weighted_ = std::max(peak_weighted_, jump.cwiseProduct(weights_).norm());
    record(t, force);
  }
  for (int i = 0; i < m_; ++i) {
    if (std::abs(human[i]) > std::abs(human_peak_[i])) human_peak_[i] = human[i];
  }
  if (lock.size() > 0) brake_peak_ = std::max(brake_peak_, lock.cwiseAbs().maxCoeff());
}

void SummaryAccumulator::record(double t, const TaskVector& force) noexcept {
  if (boxes_.empty() || in_box_ == box_width_) {
    if (boxes_.size() == kMaxBoxes) {
      // Full: neighbours merge, each box now covers twice the steps.
      for (std::size_t i = 0; i < kMaxBoxes / 2; ++i) {
        Box merged = boxes_[2 * i];
        const Box& next = boxes_[2 * i + 1];
        for (int c = 0; c < m_; ++c) {
          merged.lo[static_cast<std::size_t>(c)] = std::min(merged.lo[static_cast<std::size_t>(c)], next.lo[static_cast<std::size_t>(c)]);
          merged.hi[static_cast<std::size_t>(c)] = std::max(merged.hi[static_cast<std::size_t>(c)], next.hi[static_cast<std::size_t>(c)]);
        }
        merged.t1 = next.t1;
        boxes_[i] = merged;
      }
      boxes_.resize(kMaxBoxes / 2);
      box_width_ *= 2;
      in_box_ = box_width_;  // the last merged box is full
    }
    if (boxes_.empty() || in_box_ == box_width_) {
      Box b;
      for (int c = 0; c < m_; ++c) b.lo[static_cast<std::size_t>(c)] = b.hi[static_cast<std::size_t>(c)] = force[c];
      b.t0 = b.t1 = t;
      boxes_.push_back(b);  // within the reserved capacity: no allocation
      in_box_ = 1;
      return;
    }
  }
  Box& b = boxes_.back();
  for (int c = 0; c < m_; ++c) {
    b.lo[static_cast<std::size_t>(c)] = std::min(b.lo[static_cast<std::size_t>(c)], force[c]);
    b.hi[static_cast<std::size_t>(c)] = std::max(b.hi[static_cast<std::size_t>(c)], force[c]);
  }
  b.t1 = t;
  ++in_box_;
}

void SummaryAccumulator::finish(double band, double band_moment, Summary& s) const {
  s.force_before = before_;
  s.jump_at_fault = at_detection_ - before_;
  s.final_jump = last_ - before_;
  double f2 = 0.0, m2 = 0.0;
  for (int i = 0; i < m_; ++i) (moment_[static_cast<std::size_t>(i)] ? m2 : f2) += s.final_jump[i] * s.final_jump[i];
  s.has_moments = has_moments_;
  s.peak_force_jump = peak_force_;
  s.final_force_jump_norm = std::sqrt(f2);
  s.peak_moment_jump = peak_moment_;
  s.final_moment_jump_norm = std::sqrt(m2);
  s.peak_weighted_jump = weighted_ ? peak_weighted_ : kNaN;
  s.human_peak = human_peak_;
  s.brake_peak = brake_peak_;
  s.band = band;
  s.band_moment = band_moment;
  // Settling: the first box (from the end back) with a point possibly outside the band
  // around the final force ends the settled suffix. A box is inside when its farthest
  // corner is: exact for boxes of one step.
  s.settling_time = kNaN;
  double settled_from = kNaN;
  for (std::size_t k = boxes_.size(); k-- > 0;) {
    const Box& b = boxes_[k];
    double bf2 = 0.0, bm2 = 0.0;
    for (int c = 0; c < m_; ++c) {
      const double far = std::max(std::abs(last_[c] - b.lo[static_cast<std::size_t>(c)]),
                                  std::abs(last_[c] - b.hi[static_cast<std::size_t>(c)]));
      (moment_[static_cast<std::size_t>(c)] ? bm2 : bf2) += far * far;
    }
    if (std::sqrt(bf2) > band || std::sqrt(bm2) > band_moment) break;
    settled_from = b.t0;
  }
  // Settled only when the band has held for the last tenth of the time after the fault:
  // a force still moving at the end has no settling time.
  if (!std::isnan(settled_from) && last_t_ - settled_from >= 0.1 * (last_t_ - fault_at_) - 1e-12) {
    s.settling_time = settled_from - fault_at_;
  }
}

}  // namespace ftforce::sim::detail
