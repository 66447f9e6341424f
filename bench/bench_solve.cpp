// bench/bench_solve.cpp — solve/<case>/ftforce and solve/<case>/baseline (Google Benchmark).
//
// One benchmark iteration = one set_state on the next of the case's fixed random states,
// then every (fault set, strategy) call of the case (bench/cases.hpp). ftforce is one
// ftforce::Solver built once per case; the baseline is bench/baseline.hpp on the same inputs.
//
// Google Benchmark reports the mean time per iteration of each repetition. For the tail, each
// iteration is also timed on its own with std::chrono::steady_clock into a buffer allocated
// before the timed loop; each repetition reports its percentiles as counters (median_ns,
// p99_ns, p999_ns, max_ns), and at exit a summary over all repetitions pooled is printed to
// stderr (the numbers in BENCHMARKS.md), with baseline/ftforce ratios of the same run.
//
// Allocation witness: this executable replaces the global allocation functions (operator
// new/delete and glibc's malloc family) with counting wrappers; allocs_per_iter is the
// number of heap calls per iteration inside the timed loop.
#include "baseline.hpp"
#include "cases.hpp"

#include "ftforce/solver.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

// This executable's counting allocation functions (ftforce::heap::calls).
#define FTFORCE_DEFINE_COUNTING_HEAP
#include "counting_heap.hpp"

namespace {

using namespace ftforce;
using Clock = std::chrono::steady_clock;

// Per-iteration times of every run, by benchmark name, for the summary at exit. Google
// Benchmark also runs the loop a few times with fewer iterations to choose the count; the
// summary keeps only the runs with at least half the largest count (the measured ones).
std::map<std::string, std::vector<std::vector<std::uint32_t>>>& runs() {
  static std::map<std::string, std::vector<std::vector<std::uint32_t>>> samples;
  return samples;
}

double percentile(const std::vector<std::uint32_t>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const std::size_t i = std::min(sorted.size() - 1, static_cast<std::size_t>(p * static_cast<double>(sorted.size())));
  return sorted[i];
}

// Runs `iteration(state)` under Google Benchmark's loop, timing each call on its own.
template <class Iteration>
void timed_loop(benchmark::State& st, const std::string& name, const bench::Case& c, Iteration&& iteration) {
  std::vector<std::uint32_t> ns(static_cast<std::size_t>(st.max_iterations));
  std::size_t i = 0;
  const std::size_t count = c.states.size();
  const long heap_before = ftforce::heap::calls.load(std::memory_order_relaxed);
  for (auto _ : st) {
    const Cooperation& s = c.states[i % count];
    const Clock::time_point t0 = Clock::now();
    iteration(s);
    const Clock::time_point t1 = Clock::now();
    ns[i++] = static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
  }
  const long heap_calls = ftforce::heap::calls.load(std::memory_order_relaxed) - heap_before;
  ns.resize(i);
  runs()[name].push_back(ns);
  std::sort(ns.begin(), ns.end());
  st.counters["median_ns"] = percentile(ns, 0.5);
  st.counters["p99_ns"] = percentile(ns, 0.99);
  st.counters["p999_ns"] = percentile(ns, 0.999);
  st.counters["max_ns"] = ns.empty() ? 0.0 : ns.back();
  st.counters["allocs_per_iter"] = i > 0 ? static_cast<double>(heap_calls) / static_cast<double>(i) : 0.0;
  st.counters["solves_per_iter"] = static_cast<double>(c.calls.size());
}

void bench_ftforce(benchmark::State& st, const std::string& name, const bench::Case* c) {
  auto solver = std::make_unique<Solver>(c->chain, c->task, c->options);
  auto result = std::make_unique<Result>();
  timed_loop(st, name, *c, [&](const Cooperation& s) {
    solver->set_state(s);
    for (const bench::Call& call : c->calls) {
      solver->solve(call.faults, call.strategy, *result);
      benchmark::DoNotOptimize(result->final_jump_norm);
    }
  });
}

void bench_baseline(benchmark::State& st, const std::string& name, const bench::Case* c) {
  bench::Baseline baseline(*c);
  bench::BaselineResult result;
  timed_loop(st, name, *c, [&](const Cooperation& s) {
    baseline.set_state(s);
    for (const bench::Call& call : c->calls) {
      baseline.solve(call.faults, call.strategy, result);
      benchmark::DoNotOptimize(result.final_jump_norm);
    }
  });
}

void print_summary() {
  std::map<std::string, std::vector<std::uint32_t>> merged;
  for (const auto& [name, list] : runs()) {
    std::size_t largest = 0;
    for (const auto& r : list) largest = std::max(largest, r.size());
    std::vector<std::uint32_t>& all = merged[name];
    for (const auto& r : list) {
      if (2 * r.size() >= largest) all.insert(all.end(), r.begin(), r.end());
    }
  }
  if (merged.empty()) return;
  std::fprintf(stderr, "\nPer-iteration times over all repetitions (steady_clock, ns; one iteration = set_state + the case's solves)\n");
  std::fprintf(stderr, "%-34s %10s %10s %10s %10s %10s %12s\n", "benchmark", "samples", "median", "p99", "p99.9", "max", "base/ftforce");
  std::map<std::string, double> median_of;
  for (auto& [name, samples] : merged) {
    std::sort(samples.begin(), samples.end());
    median_of[name] = percentile(samples, 0.5);
  }
  for (auto& [name, samples] : merged) {
    std::string ratio = "";
    const std::string suffix = "/ftforce";
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      const std::string baseline = name.substr(0, name.size() - suffix.size()) + "/baseline";
      if (median_of.count(baseline) && median_of[name] > 0) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.1fx", median_of[baseline] / median_of[name]);
        ratio = buffer;
      }
    }
    std::fprintf(stderr, "%-34s %10zu %10.0f %10.0f %10.0f %10.0f %12s\n", name.c_str(), samples.size(),
                 percentile(samples, 0.5), percentile(samples, 0.99), percentile(samples, 0.999),
                 static_cast<double>(samples.back()), ratio.c_str());
  }
  std::fprintf(stderr, "heap calls counted: %s\n", FTFORCE_COUNTS_MALLOC ? "operator new and malloc" : "operator new only");
}

// --profile=<case>/<ftforce|baseline>[,iterations]: run that loop a fixed number of
// iterations (default 1024, one per state) outside Google Benchmark, in a function of its own,
// for valgrind --tool=callgrind --toggle-collect='*profile_loop*' (see BENCHMARKS.md).
__attribute__((noinline)) void profile_loop_ftforce(const bench::Case& c, int iterations) {
  auto solver = std::make_unique<Solver>(c.chain, c.task, c.options);
  auto result = std::make_unique<Result>();
  for (int i = 0; i < iterations; ++i) {
    solver->set_state(c.states[static_cast<std::size_t>(i) % c.states.size()]);
    for (const bench::Call& call : c.calls) solver->solve(call.faults, call.strategy, *result);
    benchmark::DoNotOptimize(result->final_jump_norm);
  }
}

__attribute__((noinline)) void profile_loop_baseline(const bench::Case& c, int iterations) {
  bench::Baseline baseline(c);
  bench::BaselineResult result;
  for (int i = 0; i < iterations; ++i) {
    baseline.set_state(c.states[static_cast<std::size_t>(i) % c.states.size()]);
    for (const bench::Call& call : c.calls) baseline.solve(call.faults, call.strategy, result);
    benchmark::DoNotOptimize(result.final_jump_norm);
  }
}

int profile(const std::string& spec) {
  const std::size_t slash = spec.find('/');
  const std::size_t comma = spec.find(',');
  if (slash == std::string::npos) {
    std::fprintf(stderr, "--profile=<case>/<ftforce|baseline>[,iterations]\n");
    return 1;
  }
  const std::string name = spec.substr(0, slash);
  const std::string impl = spec.substr(slash + 1, comma == std::string::npos ? std::string::npos : comma - slash - 1);
  const int iterations = comma == std::string::npos ? 1024 : std::atoi(spec.c_str() + comma + 1);
  const bench::Case c = bench::make_case(name);
  if (impl == "ftforce") {
    profile_loop_ftforce(c, iterations);
  } else if (impl == "baseline") {
    profile_loop_baseline(c, iterations);
  } else {
    std::fprintf(stderr, "unknown implementation %s\n", impl.c_str());
    return 1;
  }
  std::fprintf(stderr, "profiled %d iterations of solve/%s/%s\n", iterations, name.c_str(), impl.c_str());
  return 0;
}

// --tail=<case>[,passes]: where the tail comes from. Runs the case's 1024 states in the
// benchmark's order `passes` times (default 30) and keeps, per state, the fastest of its
// passes: the state's own cost with the machine's interruptions (preemption, interrupts) all
// but removed, since one pass in 30 is almost surely undisturbed. The percentiles of those
// per-state minima are the algorithm's tail (some states take more active-set iterations);
// the benchmark's pooled p99.9 above them is the machine's. Then the median state alone,
// repeated as often (the machine's tail for constant work), and the distribution of the
// optimal strategy's active-set iterations per state (Result::iterations, summed).
int tail(const std::string& spec) {
  const std::size_t comma = spec.find(',');
  const std::string name = spec.substr(0, comma);
  const int passes = comma == std::string::npos ? 30 : std::max(1, std::atoi(spec.c_str() + comma + 1));
  const bench::Case c = bench::make_case(name);
  auto solver = std::make_unique<Solver>(c.chain, c.task, c.options);
  auto result = std::make_unique<Result>();
  const std::size_t count = c.states.size();
  std::vector<std::uint32_t> best(count, UINT32_MAX), all;
  std::vector<std::uint32_t> iterations(count, 0);
  all.reserve(count * static_cast<std::size_t>(passes));
  // One timed iteration of the benchmark at `state`: ns, and the optimum's iterations in `its`.
  const auto timed = [&](const Cooperation& state, int& its) {
    const Clock::time_point t0 = Clock::now();
    solver->set_state(state);
    its = 0;
    for (const bench::Call& call : c.calls) {
      solver->solve(call.faults, call.strategy, *result);
      its += call.strategy == Strategy::Optimal ? result->iterations : 0;
    }
    const Clock::time_point t1 = Clock::now();
    return static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
  };
  for (int pass = 0; pass < passes; ++pass) {
    for (std::size_t i = 0; i < count; ++i) {
      int its = 0;
      const std::uint32_t ns = timed(c.states[i], its);
      best[i] = std::min(best[i], ns);
      all.push_back(ns);
      iterations[i] = static_cast<std::uint32_t>(its);
    }
  }
  // The machine alone: the median state (by its fastest pass) solved as many times as every
  // sample above. The work is identical each time, so its spread is the machine's tail for work
  // of that length, the floor under any pooled percentile of this machine.
  std::vector<std::size_t> order(count);
  for (std::size_t i = 0; i < count; ++i) order[i] = i;
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count / 2), order.end(),
                   [&](std::size_t a, std::size_t b) { return best[a] < best[b]; });
  const Cooperation& median_state = c.states[order[count / 2]];
  std::vector<std::uint32_t> same;
  same.reserve(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    int its = 0;
    same.push_back(timed(median_state, its));
  }
  std::sort(same.begin(), same.end());
  std::sort(best.begin(), best.end());
  std::sort(all.begin(), all.end());
  std::sort(iterations.begin(), iterations.end());
  std::fprintf(stderr, "solve/%s/ftforce, %zu states x %d passes (ns)\n", name.c_str(), count, passes);
  std::fprintf(stderr, "%-28s %9s %9s %9s %9s %9s %12s\n", "", "median", "p90", "p99", "p99.9", "max", "p99.9/median");
  const auto row = [](const char* label, const std::vector<std::uint32_t>& sorted) {
    const double med = percentile(sorted, 0.5);
    std::fprintf(stderr, "%-28s %9.0f %9.0f %9.0f %9.0f %9.0f %11.2fx\n", label, med, percentile(sorted, 0.9),
                 percentile(sorted, 0.99), percentile(sorted, 0.999), static_cast<double>(sorted.back()),
                 percentile(sorted, 0.999) / med);
  };
  row("every sample", all);
  row("per-state minimum", best);
  row("median state, repeated", same);
  std::fprintf(stderr, "%-28s %9.0f %9.0f %9.0f %9.0f %9.0f\n", "optimal iterations / state", percentile(iterations, 0.5),
               percentile(iterations, 0.9), percentile(iterations, 0.99), percentile(iterations, 0.999),
               static_cast<double>(iterations.back()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ftforce::heap::counting = true;  // every heap call of the process, read around the timed loops
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--profile=", 0) == 0) return profile(arg.substr(10));
    if (arg.rfind("--tail=", 0) == 0) return tail(arg.substr(7));
  }
  std::vector<std::unique_ptr<bench::Case>> cases;
  for (const std::string& name : bench::case_names()) {
    cases.push_back(std::make_unique<bench::Case>(bench::make_case(name)));
    const bench::Case* c = cases.back().get();
    const std::string ours = "solve/" + name + "/ftforce", theirs = "solve/" + name + "/baseline";
    benchmark::RegisterBenchmark(ours.c_str(), [ours, c](benchmark::State& st) { bench_ftforce(st, ours, c); });
    benchmark::RegisterBenchmark(theirs.c_str(), [theirs, c](benchmark::State& st) { bench_baseline(st, theirs, c); });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
