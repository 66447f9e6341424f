// bench/bench_optimize.cpp — `ftforce optimize`'s search (optimize::search) on one Panda pose:
// examples/scenarios/panda_optimize.yaml (6-D wrench, weights [1, 1, 1, 10, 10, 10], the 7 single
// faults), judged by the optimal strategy (the target: at most 50 ms) and by robot_first;
// beside it, in the same run, the `faults` document at one pose (analysis::run + rank_faults),
// the unit the search pays for each configuration (BENCHMARKS.md "Configuration search").
#include "ftforce/analysis.hpp"
#include "ftforce/optimize.hpp"
#include "ftforce/scenario.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace ftforce {
namespace {

// examples/scenarios/panda_optimize.yaml without its comments.
const std::string kPanda =
    "robot: panda\nangle_unit: deg\nq: [0, -30, 0, -130, 0, 110, 45]\n"
    "task: {frame: tool, components: [fx, fy, fz, mx, my, mz], joints: all, weights: [1, 1, 1, 10, 10, 10]}\n"
    "manipulator: {force: [10, -5, 20, 1.0, -0.5, 0.3]}\n"
    "human: {force: [3, 0, 5, 0.2, 0, 0], limit: {min: [-10, -10, -15, -2, -2, -1], max: [10, 10, 15, 2, 2, 1]}}\n"
    "faults: all\nstrategies: [robot_first, human_first, optimal]\n";

void search(benchmark::State& state, Strategy strategy) {
  const Scenario s = load_scenario_string(kPanda, "panda_optimize.yaml", ".");
  optimize::Options options;
  options.strategy = strategy;
  int configurations = 0;
  for (auto _ : state) {
    const optimize::Outcome o = optimize::search(s, options);
    configurations = static_cast<int>(o.samples.size());
    benchmark::DoNotOptimize(o.chosen.measures.worst_final_jump);
  }
  state.counters["configurations"] = configurations;
}

void BM_OptimizeOptimal(benchmark::State& state) { search(state, Strategy::Optimal); }
void BM_OptimizeRobotFirst(benchmark::State& state) { search(state, Strategy::RobotFirst); }

void BM_FaultsAtOnePose(benchmark::State& state) {
  const Scenario s = load_scenario_string(kPanda, "panda_optimize.yaml", ".");
  for (auto _ : state) {
    report::Report r = analysis::run(s);
    analysis::rank_faults(r);
    benchmark::DoNotOptimize(r.faults.size());
  }
}

BENCHMARK(BM_OptimizeOptimal)->Name("optimize/panda_single_faults/optimal")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizeRobotFirst)->Name("optimize/panda_single_faults/robot_first")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FaultsAtOnePose)->Name("optimize/panda_single_faults/faults_at_one_pose")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ftforce
