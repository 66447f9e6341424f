// ftforce/paper.hpp — the paper's two case studies and its printed tables, and their
// reproduction through the Solver. Room: report layer; data from the paper plus one
// function that runs the library on it. Jumps in the paper's tables are printed as the
// shortfall F - F~ = -dF (NOTES.md convention 5); the conversion happens here, once.
#pragma once

#include "ftforce/solver.hpp"

#include <optional>
#include <string>
#include <vector>

namespace ftforce::paper {

/// One case study: robot, task, the state before the fault and the locked joints.
struct CaseStudy {
  std::string name;         ///< "Case I", "Case II"
  Chain chain;
  ForceTask task;
  Cooperation state;
  FaultSet faults;
};

/// Case I: planar3 at q = [25, 90, 80] deg, mF = [45, 70, 0], hF = [5, 10, 0], human limit
/// [20, 20, 0], joint 2 locked, forces in the tool frame.
CaseStudy case_one();
/// Case II: puma560 at q = [25, 60, 10, 0, 0, 0] deg, arm joints 1-3, mF = [45, 70, 5],
/// hF = [5, 10, 5], human limit [20, 20, 20], joint 2 locked, tool frame.
CaseStudy case_two();

/// The quantities a table prints, as the paper labels its columns.
enum class Quantity { Torque, JumpAtFault, ManipulatorForce, HumanForce, FinalJump };
const char* to_string(Quantity quantity) noexcept;

/// One printed number of a table beside the value ftforce computes for it (in the paper's
/// sign convention). `printed` is empty where the paper prints "Locked" or nothing.
struct Cell {
  Quantity quantity;
  int index;                        ///< 0-based joint (Torque) or component
  std::optional<double> printed;
  double computed;
  bool locked = false;              ///< the torque of a locked joint (printed "Locked")
  [[nodiscard]] bool agrees(double tolerance = 0.01) const noexcept;
};

/// A table of the paper and its reproduction.
struct Table {
  int number;                       ///< 3, 4, 7 or 8
  std::string title;
  int case_index;                   ///< into Reproduction::cases
  Strategy strategy;
  Result result;                    ///< the strategy's result
  Result optimal;                   ///< Strategy::Optimal on the same case, for comparison
  std::vector<Cell> cells;
  /// True when the paper's printed table can be reproduced by a consistent computation.
  bool reproducible;
  std::string note;                 ///< why not, for Table 8
};

struct Reproduction {
  std::vector<CaseStudy> cases;     ///< case_one(), case_two()
  std::vector<Table> tables;        ///< 3, 4, 7, 8
  [[nodiscard]] int printed_count() const noexcept;
  [[nodiscard]] int reproduced_count(double tolerance = 0.01) const noexcept;
};

/// The value a table shows for `quantity` (entry `index`) of a result, in the paper's
/// convention: jumps as the shortfall -dF. The one place that convention is applied.
[[nodiscard]] double paper_value(const Result& result, Quantity quantity, int index) noexcept;
/// Short machine name: "torque", "jump_at_fault", "manipulator_force", "human_force", "final_jump".
const char* key(Quantity quantity) noexcept;

/// Runs both case studies through the Solver (robot_first, human_first, optimal).
/// Throws std::runtime_error if the solver rejects the paper's own inputs.
Reproduction reproduce(Prefer prefer = Prefer::Robot);

}  // namespace ftforce::paper
