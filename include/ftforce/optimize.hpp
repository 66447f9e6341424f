// ftforce/optimize.hpp — fault-tolerant configurations (`ftforce optimize`): among the joint
// vectors that hold the scenario's TCP pose within the joint limits (the self-motion of a
// redundant arm, the IK branches of a 6-joint arm), the one whose worst fault hurts least.
// Room: optimize (the configuration search). Reads scenario, ik, solver and analysis (the
// `faults` document at the chosen q is analysis::run + rank_faults, as `ftforce faults`);
// formats its own document (src/optimize_report.cpp). Set-up and batch work: allocates, may
// throw std::invalid_argument / ScenarioError.
//
// The method (src/optimize.cpp). Sampling: for an arm with r = free joints - equations > 0
// (a redundant arm), each of the two free joints that move most along the self-motion at the
// given q (the parameter joints) is held in turn on a grid over its range, and the other
// joints are solved by IK at each grid value: continuing every answer of the previous value
// (one attempt from each, so a branch is followed along the grid), from the given q, and from
// restarts at points of a seeded random stream (each grid value its own points). For r <= 0
// (a 6-joint arm at a full pose) the distinct IK answers are the branches. Each sample is
// evaluated by the Solver (every fault set by the strategy, a cold start). Refinement: the
// best few distinct samples are refined by golden-section search over their parameter joint
// within one grid step either side, re-solving IK from the sample at each value (one attempt:
// it stays on the sample's branch). Every step is a fixed sequence (attempt counts, no
// clock), so the answer is the same on every machine and every run.
#pragma once

#include "ftforce/ik.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/solver.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ftforce::optimize {

/// What a configuration is judged by, over the fault sets, for one strategy. An answer with
/// status over_torque_limit counts as no recovery (its final jump is its jump at the fault);
/// an answer with status < 0 counts as +infinity.
enum class Objective {
  WorstFinalJump,    ///< max over the fault sets of the final jump ||W dF||
  WorstJumpAtFault,  ///< max over the fault sets of the jump at the fault ||W dF0||
  MeanFinalJump,     ///< the mean over the fault sets of the final jump
};
/// "worst_final_jump", "worst_jump_at_fault", "mean_final_jump".
const char* to_string(Objective objective) noexcept;
/// The objective named `text`; std::invalid_argument listing the names otherwise.
[[nodiscard]] Objective parse_objective(std::string_view text);

/// The three measures of one configuration.
struct Measures {
  double worst_final_jump = 0.0;
  double worst_jump_at_fault = 0.0;
  double mean_final_jump = 0.0;
  /// The objective's value.
  [[nodiscard]] double value(Objective objective) const noexcept;
  /// The other jump measure, the first tie-break: the worst jump at the fault for the two
  /// final-jump objectives, the worst final jump for worst_jump_at_fault.
  [[nodiscard]] double other(Objective objective) const noexcept;
};

/// The measures of a `faults` (or `solve`) document for `strategy`: the same rule as the
/// search uses, read from the report's results. std::invalid_argument when the report has
/// no result of that strategy.
[[nodiscard]] Measures measures(const report::Report& report, Strategy strategy);

struct Options {
  Objective objective = Objective::WorstFinalJump;
  Strategy strategy = Strategy::Optimal;
  /// Parameter joints sampled (redundant arms): the free joints that move most along the
  /// self-motion at the given q, each on its own grid; >= 1.
  int parameters = 2;
  /// Values of each parameter joint, ends included; >= 2.
  int grid = 48;
  /// At most this many distinct IK answers per grid value (or branches of a 6-joint arm); >= 1.
  int branches = 8;
  /// IK restarts per grid value, each one attempt from its own point of a seeded stream (beside
  /// the continuation and the attempt from the given q); a 6-joint arm's branches get 8 times
  /// as many attempts.
  int attempts = 6;
  /// The best distinct samples refined; >= 0.
  int refine = 4;
  /// Golden-section steps per refined sample; >= 0.
  int refine_steps = 24;
  /// Seed of the IK restarts.
  std::uint64_t seed = 1;
};

/// One configuration the search evaluated.
struct Sample {
  JointVector q;       ///< rad, m (library units)
  Measures measures;
  bool refined = false;  ///< found by the refinement, not the sampling
  int parameter = -1;    ///< the joint held on a grid value when it was found (0-based); -1: none
};

struct Outcome {
  Objective objective = Objective::WorstFinalJump;
  Strategy strategy = Strategy::Optimal;
  Transform target = Transform::Identity();  ///< the TCP pose kept, base frame
  IkMode mode = IkMode::Pose;                ///< all six components, or the position alone
  FaultSet held;                             ///< joints kept at their values (pose.keep)
  int redundancy = 0;                        ///< free joints minus the equations kept
  int parameter_joint = -1;                  ///< the chosen sample's parameter joint (0-based); -1: none
  Sample given;                              ///< at the scenario's q
  Sample chosen;
  /// The distinct IK answers with the chosen configuration's parameter joint value (the
  /// branches of a 6-joint arm), each evaluated; chosen_branch indexes it (0-based).
  std::vector<Sample> branches;
  int chosen_branch = 0;
  /// Every configuration evaluated (the given one first), in the order evaluated.
  std::vector<Sample> samples;
  int sampled = 0;      ///< configurations from the sampling (the given one included)
  int refinements = 0;  ///< configurations from the refinement
  double objective_min = 0.0, objective_max = 0.0;  ///< over the finite values seen
  /// The `faults` document at the chosen q (analysis::run + rank_faults of the scenario with
  /// that q); measures(faults, strategy) is chosen.measures.
  report::Report faults;
};

/// The search. The scenario must give manipulator.force (the torques are J_task^T F at each
/// configuration; else std::invalid_argument). The `faults` document runs the scenario's
/// strategies, options.strategy added after them where the file does not list it. The pose kept: the scenario's `pose` (position alone when it has no
/// orientation, pose.keep's joints held), else the TCP pose at its q (all six components).
[[nodiscard]] Outcome search(const Scenario& scenario, const Options& options = {});

/// The document: JSON keys objective, strategy, given {q, objective, ...}, chosen {q,
/// objective, branch, ...}, faults (the `faults` document), search {samples, refinements,
/// objective_min, objective_max, ...}; q in the scenario's angle unit. Full precision.
[[nodiscard]] std::string to_json(const Outcome& outcome, const Scenario& scenario, int indent = 2);
/// A fixed-width table: given and chosen, the search, then the `faults` ranking at the chosen q.
[[nodiscard]] std::string to_table(const Outcome& outcome, const Scenario& scenario);
/// CSV: one header, rows `given`, `chosen` and one per branch.
[[nodiscard]] std::string to_csv(const Outcome& outcome, const Scenario& scenario);

}  // namespace ftforce::optimize
