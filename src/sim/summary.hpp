// src/sim/summary.hpp — the summary of a simulation, accumulated step by step (private to the
// simulation layer): the force before the fault, at the detection and at the end, the peaks,
// and the settling time from a bounded record of the force after the fault (no series kept).
// Room: simulation layer, its summary. Plain Eigen; add() never allocates (the record is
// reserved at construction).
#pragma once

#include "ftforce/simulation.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace ftforce::sim::detail {

class SummaryAccumulator {
 public:
  /// At most this many boxes of the force after the fault are kept; a longer run merges
  /// neighbours, and its settling time is then late by at most one box (documented).
  static constexpr std::size_t kMaxBoxes = std::size_t{1} << 16;

  /// `steps` the run's length; `fault_at`, `detect_at` s.
  SummaryAccumulator(const ForceTask& task, const TaskVector& weights, std::size_t steps, double fault_at,
                     double detect_at);

  /// One step: the task force, the human's force and the brakes' reaction torques.
  void add(double t, const TaskVector& force, const TaskVector& human, const JointVector& lock) noexcept;

  /// Fills the simulated parts of `summary` (the static ones are the caller's): force_before,
  /// jump_at_fault, final_jump, the peaks and final norms by unit, human_peak, brake_peak,
  /// and the settling time against `band` (N) and `band_moment` (N m), which it stores.
  void finish(double band, double band_moment, Summary& summary) const;

 private:
  struct Box {
    std::array<double, kMaxTask> lo{}, hi{};
    double t0 = 0.0, t1 = 0.0;  // the first and last step it covers
  };
  void record(double t, const TaskVector& force) noexcept;

  int m_ = 0;
  std::array<bool, kMaxTask> moment_{};  // component i is a moment (N m)
  bool has_moments_ = false;
  TaskVector weights_;
  bool weighted_ = false;
  double fault_at_ = 0.0, detect_at_ = 0.0;
  std::size_t count_ = 0;
  TaskVector before_, at_detection_, last_;
  double last_t_ = 0.0;
  double peak_force_ = 0.0, peak_moment_ = 0.0, peak_weighted_ = 0.0;
  TaskVector human_peak_;
  double brake_peak_ = 0.0;
  std::vector<Box> boxes_;
  std::size_t box_width_ = 1;  // steps per box
  std::size_t in_box_ = 0;     // steps in the last box
};

}  // namespace ftforce::sim::detail
