// examples/01_quickstart.cpp — the README's C++ tour, compiled and run by the test suite
// (test `consumer_find_package`) against the installed package, so the README cannot drift.
// The paper's Case II: a PUMA 560 and a human hold [50, 80, 10] N; joint 2 locks.
#include <ftforce/ftforce.hpp>

#include <cstdio>
#include <numbers>

int main() {
  using namespace ftforce;
  constexpr double deg = std::numbers::pi / 180.0;

  // Set-up: may allocate and throw (a message naming the bad field).
  ForceTask task;
  task.frame = Frame::Tool;                    // forces in the tool frame, as the paper
  task.components = ForceTask::forces();       // fx fy fz
  task.joints = {0, 1, 2};                     // 0-based: the arm joints produce the force
  Solver solver(robots::puma560(), task);

  Cooperation state;
  state.q.resize(6);
  state.q << 25 * deg, 60 * deg, 10 * deg, 0, 0, 0;
  state.manipulator_force = TaskVector::Zero(3);
  state.manipulator_force << 45, 70, 5;        // N; torques = J^T F
  state.human_force = TaskVector::Zero(3);
  state.human_force << 5, 10, 5;
  state.human_min = TaskVector::Constant(3, -20.0);
  state.human_max = TaskVector::Constant(3, 20.0);

  // Solve path: noexcept, no heap allocation.
  Result out;
  if (solver.set_state(state) != Status::Ok) return 1;
  for (Strategy strategy : {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}) {
    const Status s = solver.solve(FaultSet{1}, strategy, out);  // joint index 1 = "joint 2"
    std::printf("%-12s %-9s |dF| = %.4f N   torque = [%.3f, locked, %.3f] N m\n", to_string(strategy),
                to_string(s), out.final_jump_norm, out.torque[0], out.torque[2]);
  }
  return out.final_jump_norm < 1e-9 ? 0 : 1;  // the optimum recovers the force exactly
}
