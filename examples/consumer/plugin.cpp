// examples/consumer/plugin.cpp — a controller plugin as a plugin loader (ros2_control's
// pluginlib, a dlopen) sees it: a shared object whose one entry point builds a Solver and
// solves one state. Built against the installed package by tests/consumer.cmake, which
// reads its dynamic symbol table: linked with ftforce::ftforce_static it must export no
// ftforce symbol (the archive's code stays private to the plugin); linked with
// ftforce::ftforce it needs libftforce.so.
#include <ftforce/ftforce.hpp>

extern "C" __attribute__((visibility("default"))) int ftforce_consumer_plugin_solve() {
  using namespace ftforce;
  ForceTask task;
  task.frame = Frame::Tool;
  task.components = ForceTask::forces();
  task.joints = {0, 1, 2};
  Solver solver(robots::puma560(), task);
  Cooperation state;
  state.q = Eigen::VectorXd::Zero(6);
  state.q << 0.4363, 1.0472, 0.1745, 0.0, 0.1745, 0.0;
  state.manipulator_force = Eigen::Vector3d(45, 70, 5);
  state.human_force = Eigen::Vector3d(5, 10, 5);
  state.human_min = Eigen::Vector3d::Constant(-20);
  state.human_max = Eigen::Vector3d::Constant(20);
  Result out;
  if (solver.set_state(state) != Status::Ok) return -100;
  return static_cast<int>(solver.solve(FaultSet{1}, Strategy::Optimal, out));
}
