// paper.cpp — the case studies' inputs and the tables as printed in the paper
// (cited in docs/paper-reproduction.md), run through the Solver.
#include "ftforce/paper.hpp"

#include "ftforce/robots.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ftforce::paper {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TaskVector vec3(double x, double y, double z) {
  TaskVector v(3);
  v << x, y, z;
  return v;
}

// One printed column: values per row, nullopt where the paper prints nothing.
using Printed = std::vector<std::optional<double>>;

struct PrintedTable {
  int number;
  const char* title;
  int case_index;
  Strategy strategy;
  Printed torque;          // task joints; nullopt for "Locked"
  Printed jump_at_fault;   // as printed: the shortfall -dF0
  Printed manipulator_force;
  Printed human_force;
  Printed final_jump;      // as printed: the shortfall -dF
  bool reproducible;
  const char* note;
};

const std::vector<PrintedTable>& printed_tables() {
  static const std::vector<PrintedTable> tables = {
      {3, "Case I, Strategy I (robot first)", 0, Strategy::RobotFirst,
       {48.74, std::nullopt, 89.32}, {32.11, 55.17, 0}, {45, 70, 0}, {5, 10, 0}, {0, 0, 0}, true, ""},
      {4, "Case I, Strategy II (human first)", 0, Strategy::HumanFirst,
       {34.89, std::nullopt, 71.26}, {32.11, 55.17, 0}, {30, 60, 0}, {20, 20, 0}, {0, 0, 0}, true, ""},
      {7, "Case II, Strategy I (robot first)", 1, Strategy::RobotFirst,
       {-14.64, std::nullopt, -12.41}, {-1.52, 24.44, std::nullopt}, {29.86, 70.00, std::nullopt},
       {20, 10, -13.91}, {0.14, 0, 0}, true, ""},
      {8, "Case II, Strategy II (human first)", 1, Strategy::HumanFirst,
       {-18.61, std::nullopt, -8.98}, {-1.52, 24.44, std::nullopt}, {21.87, 97.44, std::nullopt},
       {6.52, -14.44, -20}, {21.87, 0, -27.30}, false,
       "printed manipulator force + human force does not add up to the task force [50, 80, 10], "
       "and its human y-component moves away from the shortfall; no consistent reading "
       "reproduces it (docs/paper-reproduction.md)"},
  };
  return tables;
}

void add_cells(std::vector<Cell>& cells, Quantity quantity, const Printed& printed, const Result& result) {
  for (std::size_t i = 0; i < printed.size(); ++i) {
    const int index = static_cast<int>(i);
    cells.push_back({quantity, index, printed[i], paper_value(result, quantity, index)});
  }
}

}  // namespace

CaseStudy case_one() {
  CaseStudy c{"Case I", robots::planar3(), ForceTask{}, Cooperation{}, FaultSet{1}};
  c.task.frame = Frame::Tool;
  c.task.components = ForceTask::forces();
  c.state.q.resize(3);
  c.state.q << 25 * kDeg, 90 * kDeg, 80 * kDeg;
  c.state.manipulator_force = vec3(45, 70, 0);
  c.state.human_force = vec3(5, 10, 0);
  c.state.human_min = vec3(-20, -20, 0);
  c.state.human_max = vec3(20, 20, 0);
  return c;
}

CaseStudy case_two() {
  CaseStudy c{"Case II", robots::puma560(), ForceTask{}, Cooperation{}, FaultSet{1}};
  c.task.frame = Frame::Tool;
  c.task.components = ForceTask::forces();
  c.task.joints = {0, 1, 2};  // "provided by only the arm joints"
  c.state.q.resize(6);
  c.state.q << 25 * kDeg, 60 * kDeg, 10 * kDeg, 0, 0, 0;
  c.state.manipulator_force = vec3(45, 70, 5);
  c.state.human_force = vec3(5, 10, 5);
  c.state.human_min = vec3(-20, -20, -20);
  c.state.human_max = vec3(20, 20, 20);
  return c;
}

const char* to_string(Quantity quantity) noexcept {
  switch (quantity) {
    case Quantity::Torque: return "joint torque after compensation";
    case Quantity::JumpAtFault: return "force jump at fault time";
    case Quantity::ManipulatorForce: return "manipulator force after compensation";
    case Quantity::HumanForce: return "human force";
    case Quantity::FinalJump: return "force jump";
  }
  return "?";
}

double paper_value(const Result& r, Quantity quantity, int index) noexcept {
  const Eigen::Index i = index;
  switch (quantity) {
    case Quantity::Torque: return r.torque[i];
    case Quantity::JumpAtFault: return -r.jump_at_fault[i];  // printed as the shortfall F - F~
    case Quantity::ManipulatorForce: return r.manipulator_force[i];
    case Quantity::HumanForce: return r.human_force[i];
    case Quantity::FinalJump: return -r.final_jump[i];
  }
  return 0.0;
}

const char* key(Quantity quantity) noexcept {
  switch (quantity) {
    case Quantity::Torque: return "torque";
    case Quantity::JumpAtFault: return "jump_at_fault";
    case Quantity::ManipulatorForce: return "manipulator_force";
    case Quantity::HumanForce: return "human_force";
    case Quantity::FinalJump: return "final_jump";
  }
  return "?";
}

bool Cell::agrees(double tolerance) const noexcept {
  return printed && std::abs(*printed - computed) <= tolerance + 1e-9;
}

int Reproduction::printed_count() const noexcept {
  int count = 0;
  for (const Table& t : tables) {
    for (const Cell& c : t.cells) count += c.printed ? 1 : 0;
  }
  return count;
}

int Reproduction::reproduced_count(double tolerance) const noexcept {
  int count = 0;
  for (const Table& t : tables) {
    for (const Cell& c : t.cells) count += c.agrees(tolerance) ? 1 : 0;
  }
  return count;
}

Reproduction reproduce(Prefer prefer) {
  Reproduction out;
  out.cases = {case_one(), case_two()};
  out.tables.reserve(printed_tables().size());
  for (const PrintedTable& printed : printed_tables()) {
    const CaseStudy& cs = out.cases[static_cast<std::size_t>(printed.case_index)];
    SolverOptions options;
    options.prefer = prefer;
    Solver solver(cs.chain, cs.task, options);
    if (solver.set_state(cs.state) != Status::Ok) {
      throw std::runtime_error(cs.name + ": the solver rejects the paper's state");
    }
    Table table{printed.number, printed.title, printed.case_index, printed.strategy, {}, {}, {}, printed.reproducible, printed.note};
    solver.solve(cs.faults, printed.strategy, table.result);
    solver.solve(cs.faults, Strategy::Optimal, table.optimal);
    if (table.result.status < Status::Ok || table.optimal.status < Status::Ok) {
      throw std::runtime_error(cs.name + ": the solver failed on the paper's fault");
    }
    const Result& r = table.result;
    for (std::size_t i = 0; i < printed.torque.size(); ++i) {
      const int index = static_cast<int>(i);
      Cell cell{Quantity::Torque, index, printed.torque[i], paper_value(r, Quantity::Torque, index)};
      cell.locked = ((r.locked >> i) & 1u) != 0;
      table.cells.push_back(cell);
    }
    add_cells(table.cells, Quantity::JumpAtFault, printed.jump_at_fault, r);
    add_cells(table.cells, Quantity::ManipulatorForce, printed.manipulator_force, r);
    add_cells(table.cells, Quantity::HumanForce, printed.human_force, r);
    add_cells(table.cells, Quantity::FinalJump, printed.final_jump, r);
    out.tables.push_back(std::move(table));
  }
  return out;
}

}  // namespace ftforce::paper
