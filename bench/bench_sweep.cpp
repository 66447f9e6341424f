// bench/bench_sweep.cpp — analysis::sweep over the benchmark's random states: poses per
// second with one and two threads, and the cost per solve inside a sweep against the solve
// benchmark's (solve/<case>/ftforce: median_ns / solves_per_iter; BENCHMARKS.md).
//   sweep/panda_all_single/threads:T  Panda 6-D wrench, every single fault, the three strategies
//   sweep/iiwa14_pairs/threads:T      iiwa14 forces, every pair locked, optimal
// Each pose is one of the case's 1024 states, forces and all (PoseSource::fill_state): the
// very inputs of solve/<case>/ftforce, so the two costs per solve compare like for like.
//   sweep/<case>/two_independent      two one-thread sweeps at once: the ceiling of the machine
//   sweep/<case>/held_forces          one thread, the first state's forces held at every pose,
//                                     as `ftforce sweep` holds the scenario's (some poses then
//                                     have no answer, as in a real sweep)
#include "cases.hpp"

#include "ftforce/analysis.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <thread>
#include <vector>

namespace ftforce {
namespace {

Scenario scenario_of(const bench::Case& c) {
  Scenario s{.source = c.name,
             .robot = {},
             .chain = c.chain,
             .angle_unit = AngleUnit::Radian,
             .task = resolve_task(c.chain, c.task),
             .state = c.states.front(),
             .options = c.options,
             .faults = {},
             .all_single_faults = false,
             .faults_up_to = 0,
             .strategies = {},
             .warnings = {},
             .largest = {},
             .tool = {},
             .pose = {},
             .notes = {},
             .simulation = {}};
  for (const bench::Call& call : c.calls) {
    if (std::find(s.faults.begin(), s.faults.end(), call.faults) == s.faults.end()) s.faults.push_back(call.faults);
    if (std::find(s.strategies.begin(), s.strategies.end(), call.strategy) == s.strategies.end()) {
      s.strategies.push_back(call.strategy);
    }
  }
  return s;
}

// The case's states as a sweep's poses: each pose's q and, with `own_forces`, its forces and
// human limits too (the very inputs of solve/<case>/ftforce).
analysis::PoseSource poses_of(const bench::Case* c, bool own_forces) {
  analysis::PoseSource poses;
  poses.count = c->states.size();
  poses.fill = [c](std::size_t index, JointVector& q, JointVector& q_out) {
    q = c->states[index].q;
    q_out = q;
  };
  if (own_forces) {
    poses.fill_state = [c](std::size_t index, Cooperation& state) {
      const Cooperation& own = c->states[index];
      state.manipulator_force = own.manipulator_force;
      state.human_force = own.human_force;
      state.human_min = own.human_min;
      state.human_max = own.human_max;
    };
  }
  return poses;
}

void bench_sweep(benchmark::State& st, const bench::Case* c, int threads, bool own_forces) {
  const Scenario s = scenario_of(*c);
  const analysis::PoseSource poses = poses_of(c, own_forces);
  analysis::SweepOptions options;
  options.threads = threads;
  std::size_t answered = 0;
  for (auto _ : st) {
    analysis::sweep(s, s.faults, poses, [&](const analysis::PoseOutcome& p) { answered += p.status >= Status::Ok; },
                    options);
  }
  const double pose_count = static_cast<double>(poses.count) * static_cast<double>(st.iterations());
  const double solves = static_cast<double>(s.faults.size() * s.strategies.size());
  st.counters["poses_per_s"] = benchmark::Counter(pose_count, benchmark::Counter::kIsRate);
  // Wall time per solve, all threads together: (time / poses) / solves per pose.
  st.counters["ns_per_solve"] =
      benchmark::Counter(pose_count * solves * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["solves_per_pose"] = solves;
  st.counters["answered_fraction"] = pose_count > 0 ? static_cast<double>(answered) / pose_count : 0.0;
}

// The machine's own ceiling for two threads: two single-thread sweeps of the same poses at
// once, each on its own thread with its own Solver, no hand-over between them. poses_per_s
// counts both, so threads:2 / threads:1 compares with two_independent / threads:1.
void bench_two_independent(benchmark::State& st, const bench::Case* c) {
  const Scenario s = scenario_of(*c);
  const analysis::PoseSource poses = poses_of(c, true);
  analysis::SweepOptions options;
  options.threads = 1;
  const auto one = [&] { analysis::sweep(s, s.faults, poses, [](const analysis::PoseOutcome&) {}, options); };
  for (auto _ : st) {
    std::thread other(one);
    one();
    other.join();
  }
  const double pose_count = 2.0 * static_cast<double>(poses.count) * static_cast<double>(st.iterations());
  st.counters["poses_per_s"] = benchmark::Counter(pose_count, benchmark::Counter::kIsRate);
}

const bool registered = [] {
  for (const char* name : {"panda_all_single", "iiwa14_pairs"}) {
    const bench::Case* c = new bench::Case(bench::make_case(name));  // lives for the process
    for (int threads : {1, 2}) {
      const std::string label = std::string("sweep/") + name + "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(label.c_str(),
                                   [c, threads](benchmark::State& st) { bench_sweep(st, c, threads, true); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
    const std::string two = std::string("sweep/") + name + "/two_independent";
    benchmark::RegisterBenchmark(two.c_str(), [c](benchmark::State& st) { bench_two_independent(st, c); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    const std::string held = std::string("sweep/") + name + "/held_forces";
    benchmark::RegisterBenchmark(held.c_str(), [c](benchmark::State& st) { bench_sweep(st, c, 1, false); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace
}  // namespace ftforce
