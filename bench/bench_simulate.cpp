// bench/bench_simulate.cpp — simulate/puma560_case2/solver_in_loop and .../physics_only
// (Google Benchmark): one iteration is one second of simulated time of the paper's Case II
// (PUMA 560, 6 DOF, point hold, gravity on) at 1 kHz. In solver_in_loop the fault acts at
// the first step after t = 0 (a fault at 0 is refused) and the controller calls the real-time
// Solver (set_state + solve) every step from then on (999 of 1000); in
// physics_only the fault never comes (the baseline: MuJoCo and the motor torques alone).
// The counter realtime_factor is simulated seconds per CPU second of the benchmark thread
// (CPU, not wall time: on a shared machine wall time counts the other processes); the ratio of the
// two rows is the cost of the solver in the loop. Recording the samples is included.
#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

const char* kCaseTwo =
    "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 0, 0]\n"
    "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
    "manipulator: {force: [45, 70, 5]}\nhuman: {force: [5, 10, 5], limit: [20, 20, 20]}\nfaults: [[2]]\n"
    "simulation:\n  duration: 1.0\n  timestep: 0.001\n  hold: {type: point}\n"
    "  fault: {joints: [2], at: 0.001, kind: task_torque_loss}\n  detection_delay: 0.0\n  strategy: robot_first\n";

void run(benchmark::State& st, bool solver_in_loop) {
  if (!ftforce::sim::available()) {
    st.SkipWithError("built without MuJoCo");
    return;
  }
  ftforce::Scenario s = ftforce::load_scenario_string(kCaseTwo, "bench", "");
  if (!solver_in_loop) s.simulation->fault.at = 0.999;  // the last step: one Solver call
  double simulated = 0.0;
  for (auto _ : st) {
    const ftforce::sim::Outcome o = ftforce::sim::simulate(s);
    benchmark::DoNotOptimize(o.samples.back().force.data());
    simulated += s.simulation->duration;
  }
  st.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void solver_in_loop(benchmark::State& st) { run(st, true); }
void physics_only(benchmark::State& st) { run(st, false); }

}  // namespace

BENCHMARK(solver_in_loop)->Name("simulate/puma560_case2/solver_in_loop")->Unit(benchmark::kMillisecond);
BENCHMARK(physics_only)->Name("simulate/puma560_case2/physics_only")->Unit(benchmark::kMillisecond);
