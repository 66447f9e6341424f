// analysis.cpp — runs of a scenario: at its pose, every fault ranked, and over many poses
// (see analysis.hpp). The sweep's workers each own a Solver; the outcomes go to the sink in
// pose order through a bounded ring, so the output does not depend on the thread count.
#include "ftforce/analysis.hpp"

#include "ftforce/threads.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>

namespace ftforce::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool has_jump(Status status) { return status != Status::InvalidInput && status != Status::NoState; }

bool joints_before(const FaultSet& a, const FaultSet& b) {
  const std::vector<int> la = a.joints(), lb = b.joints();
  return std::lexicographical_compare(la.begin(), la.end(), lb.begin(), lb.end());
}

// One fault set as a ranking reads it: its final jump (infinite: no answer) and its jump at
// the fault (0: none).
struct Ranked {
  std::size_t fault = 0;
  double final_norm = 0.0;
  double jump_norm = 0.0;
};

// What the ranking treats as equal final jumps, in force units (the weighted norms').
struct TieRule {
  double tolerance = 0.0;   // max(tie_tolerance, jump_tolerance)
  double force_norm = 0.0;  // ||W F|| before the fault

  [[nodiscard]] bool tied(const Ranked& a, const Ranked& b) const {
    if (std::isinf(a.final_norm) || std::isinf(b.final_norm)) return a.final_norm == b.final_norm;
    return std::abs(a.final_norm - b.final_norm) <=
           tolerance * (1.0 + force_norm + std::max(a.jump_norm, b.jump_norm));
  }
};

TieRule tie_rule(double tie_tolerance, double jump_tolerance, double force_norm) {
  return {std::max(tie_tolerance, jump_tolerance), std::isfinite(force_norm) ? force_norm : 0.0};
}

// Worst first: by the final jump, where a run of final jumps each within the tolerance of the
// run's largest counts as one (rounding must not order them); within a run by the jump at
// the fault (larger first), then by the joint numbers. The same order for any input order.
void rank(std::vector<Ranked>& entries, const std::vector<FaultSet>& faults, const TieRule& rule) {
  const auto after_ties = [&](const Ranked& a, const Ranked& b) {
    if (a.jump_norm != b.jump_norm) return a.jump_norm > b.jump_norm;
    return joints_before(faults[a.fault], faults[b.fault]);
  };
  std::sort(entries.begin(), entries.end(), [&](const Ranked& a, const Ranked& b) {
    if (a.final_norm != b.final_norm) return a.final_norm > b.final_norm;
    return after_ties(a, b);
  });
  for (std::size_t start = 0; start < entries.size();) {
    std::size_t end = start + 1;
    while (end < entries.size() && rule.tied(entries[start], entries[end])) ++end;
    std::sort(entries.begin() + static_cast<std::ptrdiff_t>(start), entries.begin() + static_cast<std::ptrdiff_t>(end),
              after_ties);
    start = end;
  }
}

// ||W v|| computed as Solver::weighted_norm computes it (the sweep's rows use that one).
double weighted_norm(const TaskVector& v, const std::vector<double>& weights) {
  TaskVector w = TaskVector::Ones(v.size());
  bool weighted = false;
  for (Eigen::Index i = 0; i < v.size() && static_cast<std::size_t>(i) < weights.size(); ++i) {
    w[i] = weights[static_cast<std::size_t>(i)];
    weighted = weighted || w[i] != 1.0;
  }
  return weighted ? v.cwiseProduct(w).norm() : v.norm();
}

// The one set of summary rules, over any table of fault sets x strategies.
// jump(f, &norm) -> whether fault f has a jump at the fault; result(f, s, &norm) -> status.
template <class Jump, class Answer>
report::FaultSummary summary_of(const std::vector<FaultSet>& faults, const std::vector<Strategy>& strategies,
                                const TieRule& rule, Jump jump, Answer answer) {
  report::FaultSummary out;
  out.fault_sets = static_cast<int>(faults.size());
  for (Strategy k : strategies) {
    report::StrategySummary entry;
    entry.strategy = k;
    out.strategies.push_back(entry);
  }
  std::vector<double> jumps(faults.size(), 0.0);
  for (std::size_t f = 0; f < faults.size(); ++f) {
    double norm = 0.0;
    if (!jump(f, norm)) continue;
    jumps[f] = norm;
    // The largest; among equal ones the first by joint numbers (whatever the order of faults).
    if (!out.has_worst_jump || norm > out.worst_jump_at_fault ||
        (norm == out.worst_jump_at_fault && joints_before(faults[f], out.worst_jump_locked))) {
      out.has_worst_jump = true;
      out.worst_jump_at_fault = norm;
      out.worst_jump_locked = faults[f];
    }
  }
  std::vector<Ranked> answered;
  for (std::size_t s = 0; s < strategies.size(); ++s) {
    report::StrategySummary& k = out.strategies[s];
    answered.clear();
    for (std::size_t f = 0; f < faults.size(); ++f) {
      double final_norm = 0.0;
      const Status status = answer(f, s, final_norm);
      if (status == Status::Ok) ++k.recoverable;
      if (status == Status::OverTorqueLimit) ++k.over_torque_limit;
      if (status > Status::Ok && status != Status::OverTorqueLimit) ++k.degraded;
      if (status < Status::Ok) {
        ++k.failed;
        continue;
      }
      answered.push_back({f, final_norm, jumps[f]});
    }
    if (answered.empty()) continue;
    // The worst is the ranking's first, so that it does not depend on rounding or on the order.
    rank(answered, faults, rule);
    k.has_worst = true;
    k.worst_final_jump = answered.front().final_norm;
    k.worst = faults[answered.front().fault];
  }
  return out;
}

TieRule tie_rule_of(const report::Report& report) {
  return tie_rule(report.tie_tolerance, report.jump_tolerance,
                  report.status >= Status::Ok ? weighted_norm(report.task_force, report.task.weights) : 0.0);
}

}  // namespace

report::Report run(Solver& solver, const Cooperation& state, const std::vector<FaultSet>& faults,
                   const std::vector<Strategy>& strategies, std::string robot) {
  const Status state_status = solver.set_state(state);
  report::Report report = report::make_report(solver, state, std::move(robot));
  report.status = state_status;
  if (state_status < Status::Ok) report.message = report::explain(solver, state, state_status);
  report.faults.reserve(faults.size());
  for (const FaultSet& fault : faults) {
    report::FaultReport f{fault, {}, {}};
    for (Strategy strategy : strategies) {
      Result result;
      Status status = state_status;
      if (state_status < Status::Ok) {
        result.status = state_status;
        result.strategy = strategy;
        result.faults = fault;
      } else {
        status = solver.solve(fault, strategy, result);
      }
      f.messages.push_back(status < Status::Ok ? (state_status < Status::Ok
                                                       ? report.message
                                                       : report::explain(solver, state, status, &fault, strategy))
                                               : std::string{});
      f.results.push_back(result);
    }
    if (state_status >= Status::Ok) f.condition_number = solver.reduced_condition_number();
    report.faults.push_back(std::move(f));
  }
  return report;
}

namespace {

// The scenario's policies on a run at its pose: the errors of the input, then the warnings.
report::Report with_policies(const Scenario& scenario, const Policy& policy, const std::vector<FaultSet>& faults,
                             const std::vector<Strategy>& strategies) {
  Solver solver(scenario.chain, scenario.task, scenario.options);
  report::Report report = run(solver, scenario.state, faults, strategies, scenario.robot.name);
  report.source = scenario.source;
  if (report.status == Status::InvalidInput && !scenario.largest.key.empty()) {
    throw ScenarioError(scenario.source, scenario.largest.line, scenario.largest.key,
                        scenario.largest.text +
                            " is so large that the forces or torques computed from it overflow a double (it is "
                            "the largest number in the file; scale the problem down)");
  }
  if ((policy.strict || scenario.unreachable_is_error) && report.force_unreachable) {
    const std::string problem = report::unreachable_force_problem(report);
    throw ScenarioError(scenario.source, scenario.manipulator_force_line, "manipulator.force",
                        problem.substr(problem.find(": ") + 2) +
                            (policy.strict ? " (--strict)" : " (on_unreachable: error)"));
  }
  report.warnings = scenario.warnings;
  report::add_diagnostic_warnings(report);
  return report;
}

}  // namespace

report::Report before_fault(const Scenario& scenario, const Policy& policy) {
  return with_policies(scenario, policy, {}, {});
}

report::Report run(const Scenario& scenario, const Policy& policy) {
  return with_policies(scenario, policy, scenario.faults, scenario.strategies);
}

bool any_failed(const report::Report& report) {
  if (report.status < Status::Ok) return true;
  for (const report::FaultReport& f : report.faults) {
    for (const Result& r : f.results) {
      if (r.status < Status::Ok) return true;
    }
  }
  return false;
}

report::FaultSummary summarise(const report::Report& report) {
  std::vector<FaultSet> faults;
  for (const report::FaultReport& f : report.faults) faults.push_back(f.faults);
  std::vector<Strategy> strategies;
  if (!report.faults.empty()) {
    for (const Result& r : report.faults.front().results) strategies.push_back(r.strategy);
  }
  const bool state_ok = report.status >= Status::Ok;
  return summary_of(
      faults, strategies, tie_rule_of(report),
      [&](std::size_t f, double& norm) {
        const report::FaultReport& fr = report.faults[f];
        if (!state_ok || fr.results.empty() || !has_jump(fr.results.front().status)) return false;
        norm = fr.results.front().jump_at_fault_norm;
        return true;
      },
      [&](std::size_t f, std::size_t s, double& norm) {
        const Result& r = report.faults[f].results[s];
        norm = r.final_jump_norm;
        return state_ok ? r.status : report.status;
      });
}

report::FaultSummary summarise(const PoseOutcome& pose, const std::vector<FaultSet>& faults,
                               const std::vector<Strategy>& strategies) {
  const std::size_t ns = strategies.size();
  const bool state_ok = pose.status >= Status::Ok;
  return summary_of(
      faults, strategies, tie_rule(pose.tie_tolerance, pose.jump_tolerance, state_ok ? pose.task_force_norm : 0.0),
      [&](std::size_t f, double& norm) {
        if (!state_ok || !has_jump(pose.statuses[f * ns])) return false;
        norm = pose.jump_at_fault_norm[f];
        return true;
      },
      [&](std::size_t f, std::size_t s, double& norm) {
        if (state_ok) norm = pose.final_jump_norm[f * ns + s];
        return pose.statuses[f * ns + s];
      });
}

void rank_faults(report::Report& report) {
  std::size_t key = 0;
  if (!report.faults.empty()) {
    const std::vector<Result>& first = report.faults.front().results;
    for (std::size_t s = 0; s < first.size(); ++s) {
      if (first[s].strategy == Strategy::Optimal) key = s;
    }
  }
  const bool state_ok = report.status >= Status::Ok;
  std::vector<FaultSet> faults;
  std::vector<Ranked> entries;
  for (std::size_t i = 0; i < report.faults.size(); ++i) {
    const report::FaultReport& f = report.faults[i];
    faults.push_back(f.faults);
    Ranked entry{i, kInf, 0.0};  // no answer: worst
    if (state_ok && key < f.results.size() && f.results[key].status >= Status::Ok) {
      entry.final_norm = f.results[key].final_jump_norm;
    }
    if (state_ok && !f.results.empty() && has_jump(f.results.front().status)) {
      entry.jump_norm = f.results.front().jump_at_fault_norm;
    }
    entries.push_back(entry);
  }
  rank(entries, faults, tie_rule_of(report));
  std::vector<report::FaultReport> ranked;
  ranked.reserve(entries.size());
  for (const Ranked& entry : entries) ranked.push_back(std::move(report.faults[entry.fault]));
  report.faults = std::move(ranked);
  report.summary = summarise(report);
}

// ---- poses ----------------------------------------------------------------------------------------

std::size_t grid_size(const Chain& chain, const std::vector<GridAxis>& axes) {
  if (axes.empty()) throw std::invalid_argument("the grid names no joint");
  std::size_t total = 1;
  std::uint32_t seen = 0;
  for (const GridAxis& a : axes) {
    if (a.joint < 0 || a.joint >= chain.dof()) {
      throw std::invalid_argument("joint " + std::to_string(a.joint + 1) + " is out of range 1.." +
                                  std::to_string(chain.dof()));
    }
    if ((seen >> a.joint) & 1u) throw std::invalid_argument("joint " + std::to_string(a.joint + 1) + " is named twice");
    seen |= 1u << a.joint;
    if (a.count < 1) throw std::invalid_argument("joint " + std::to_string(a.joint + 1) + ": COUNT must be >= 1");
    if (!std::isfinite(a.from) || !std::isfinite(a.to)) {
      throw std::invalid_argument("joint " + std::to_string(a.joint + 1) + ": FROM and TO must be finite");
    }
    total *= static_cast<std::size_t>(a.count);
    if (total > (std::size_t{1} << 40)) throw std::invalid_argument("the grid has more than 2^40 poses");
  }
  return total;
}

namespace {

// `value` as a person would write it: rounded to 15 significant digits (14.999999999999998
// -> 15, 0.09999999999999999 -> 0.1), unless that moves it by more than a millionth of the
// grid's step (a grid over the 16th digit keeps its values distinct) or out of the doubles.
double as_written(double value, double step) {
  char text[40];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, value, std::chars_format::general, 15);
  if (ec != std::errc()) return value;
  double rounded = value;
  const auto [ptr, read] = std::from_chars(text, end, rounded);
  if (read != std::errc() || ptr != end || !std::isfinite(rounded)) return value;
  return std::abs(rounded - value) <= 1e-6 * std::abs(step) ? rounded : value;
}

}  // namespace

double grid_value(const std::vector<GridAxis>& axes, std::size_t a, std::size_t index) {
  // Row-major: the last axis varies fastest.
  std::size_t stride = 1;
  for (std::size_t b = axes.size(); b-- > a + 1;) stride *= static_cast<std::size_t>(axes[b].count);
  const GridAxis& axis = axes[a];
  const std::size_t k = (index / stride) % static_cast<std::size_t>(axis.count);
  if (axis.count == 1 || k == 0) return axis.from;
  if (k + 1 == static_cast<std::size_t>(axis.count)) return axis.to;  // the end exactly
  const double t = static_cast<double>(k) / static_cast<double>(axis.count - 1);
  const double span = axis.to - axis.from;
  // TO - FROM overflows for ends of opposite signs near the largest double: weigh the ends instead.
  const double value = std::isfinite(span) ? axis.from + span * t : axis.from * (1.0 - t) + axis.to * t;
  const double step = std::isfinite(span) ? span / static_cast<double>(axis.count - 1)
                                          : axis.to / static_cast<double>(axis.count - 1) -
                                                axis.from / static_cast<double>(axis.count - 1);
  return as_written(value, step);
}

std::uint64_t splitmix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void sample_ranges(const Chain& chain, std::vector<double>& lo, std::vector<double>& hi) {
  lo.assign(static_cast<std::size_t>(chain.dof()), 0.0);
  hi.assign(static_cast<std::size_t>(chain.dof()), 0.0);
  for (int j = 0; j < chain.dof(); ++j) {
    const Joint& joint = chain.joint(j);
    double a = joint.q_min, b = joint.q_max;
    if (!std::isfinite(a) || !std::isfinite(b)) {
      if (joint.type != JointType::Revolute) {
        throw std::invalid_argument("joint " + std::to_string(j + 1) + " ('" + joint.name +
                                    "') is prismatic and has no limits to sample within");
      }
      a = -std::numbers::pi;
      b = std::numbers::pi;
    }
    lo[static_cast<std::size_t>(j)] = a;
    hi[static_cast<std::size_t>(j)] = b;
  }
}

JointVector sample_pose(const std::vector<double>& lo, const std::vector<double>& hi, std::uint64_t seed,
                        std::size_t index) {
  const std::size_t n = lo.size();
  JointVector q(static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint64_t counter = static_cast<std::uint64_t>(index) * n + j + 1;
    const std::uint64_t x = splitmix64(seed + counter * 0x9E3779B97F4A7C15ull);
    const double u = static_cast<double>(x >> 11) * 0x1.0p-53;
    const volatile double span = hi[j] - lo[j];  // volatile: no fused multiply-add
    const volatile double step = u * span;
    q[static_cast<Eigen::Index>(j)] = lo[j] + step;
  }
  return q;
}

// ---- the sweep -----------------------------------------------------------------------------------

namespace {

void solve_pose(Solver& solver, Cooperation& state, const std::vector<FaultSet>& faults,
                const std::vector<Strategy>& strategies, bool unreachable_is_error, Result& result, PoseOutcome& out) {
  const std::size_t ns = strategies.size();
  // Each pose from a cold start: its numbers then do not depend on which poses this
  // thread solved before it, so the output is the same bytes for every thread count and
  // every slice, and a row equals `ftforce solve` at that pose.
  solver.forget_warm_starts();
  out.status = solver.set_state(state);
  out.rank = out.status >= Status::Ok ? solver.rank() : 0;
  out.task_force_norm = out.status >= Status::Ok ? solver.weighted_norm(solver.task_force()) : 0.0;
  out.jump_tolerance = solver.options().jump_tolerance;
  out.tie_tolerance = solver.options().tie_tolerance;
  out.jump_at_fault_norm.assign(faults.size(), 0.0);
  out.final_jump_norm.assign(faults.size() * ns, 0.0);
  out.force_unreachable = false;
  if (out.status >= Status::Ok) {
    out.force_unreachable = report::force_unreachable(state.manipulator_force, solver.manipulator_force());
    if (out.force_unreachable && unreachable_is_error) {
      out.status = Status::ForceUnreachable;
      out.rank = 0;
      out.task_force_norm = 0.0;
    }
  }
  out.statuses.assign(faults.size() * ns, out.status);
  if (out.status < Status::Ok) return;
  for (std::size_t f = 0; f < faults.size(); ++f) {
    for (std::size_t s = 0; s < ns; ++s) {
      const Status status = solver.solve(faults[f], strategies[s], result);
      out.statuses[f * ns + s] = status;
      out.final_jump_norm[f * ns + s] = result.final_jump_norm;
      if (s == 0) out.jump_at_fault_norm[f] = result.jump_at_fault_norm;
    }
  }
}

}  // namespace

std::size_t sweep(const Scenario& scenario, const std::vector<FaultSet>& faults, const PoseSource& poses,
                  const std::function<void(const PoseOutcome&)>& sink, const SweepOptions& options) {
  if (scenario.state.manipulator_force.size() == 0) {
    throw std::invalid_argument(
        "manipulator.torque: a sweep needs manipulator.force (the torques are J_task^T F at each pose)");
  }
  const std::size_t total = poses.count;
  const bool unreachable_is_error = options.policy.strict || scenario.unreachable_is_error;
  // The budget is checked before any Solver is made (a request of 10^6 threads is refused, not tried).
  int threads = options.threads > 0 ? static_cast<int>(check_threads(options.threads, "threads")) : default_threads();
  if (static_cast<std::size_t>(threads) > std::max<std::size_t>(total, 1)) threads = static_cast<int>(std::max<std::size_t>(total, 1));
  const auto stopped = [&] { return options.stop != nullptr && options.stop->load(std::memory_order_relaxed); };
  // One Solver per thread (constructed here, so a bad task throws before any work).
  std::vector<Solver> solvers;
  solvers.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) solvers.emplace_back(scenario.chain, scenario.task, scenario.options);

  if (threads == 1) {
    Cooperation state = scenario.state;
    Result result;
    PoseOutcome out;
    JointVector q;
    std::size_t done = 0;
    for (; done < total && !stopped(); ++done) {
      poses.fill(done, q, out.q_out);
      state.q = q;
      if (poses.fill_state) poses.fill_state(done, state);
      out.index = done;
      solve_pose(solvers[0], state, faults, scenario.strategies, unreachable_is_error, result, out);
      sink(out);
      if (options.progress) options.progress(done + 1, total);
    }
    return done;
  }

  // The calling thread is a worker too: with as many threads as cores, a separate sink
  // thread would compete with the workers for a core at every hand-over. Each thread takes
  // a run of consecutive poses at most a window ahead of the sink and leaves the outcomes
  // in their ring slots; between runs the calling thread hands every ready slot, in order,
  // to the sink. Wake-ups go only to a thread that waits for them (a notify per pose costs
  // futex calls and context switches worth a good part of a core).
  const std::size_t window = static_cast<std::size_t>(threads) * 64;
  constexpr std::size_t kRun = 8;  // poses a thread takes at a time (one lock per run)
  std::vector<PoseOutcome> ring(window);
  std::vector<char> ready(window, 0);
  std::mutex mutex;
  std::condition_variable slot_free, slot_ready;
  std::size_t next = 0;         // next index to hand out
  std::size_t emitted = 0;      // poses given to the sink
  bool quit = false;
  bool sink_waiting = false;    // the calling thread waits for slot `emitted`
  int workers_waiting = 0;      // workers wait for a free slot
  const auto can_take = [&] { return next < total && next < emitted + window; };

  // Takes the next run under `lock`; false when there is none to take now.
  const auto take_run = [&](std::size_t& begin, std::size_t& end) {
    if (quit || !can_take()) return false;
    begin = next;
    end = std::min({total, next + kRun, emitted + window});
    next = end;
    return true;
  };
  // Solves poses [begin, end) with `solver` (no lock held). False when stopped.
  const auto solve_run = [&](Solver& solver, Cooperation& state, Result& result, JointVector& q, std::size_t begin,
                             std::size_t end) {
    for (std::size_t index = begin; index < end; ++index) {
      if (stopped()) {
        std::lock_guard lock(mutex);
        quit = true;
        slot_ready.notify_all();
        slot_free.notify_all();
        return false;
      }
      PoseOutcome& out = ring[index % window];
      poses.fill(index, q, out.q_out);
      state.q = q;
      if (poses.fill_state) poses.fill_state(index, state);
      out.index = index;
      solve_pose(solver, state, faults, scenario.strategies, unreachable_is_error, result, out);
      bool wake = false;
      {
        std::lock_guard lock(mutex);
        ready[index % window] = 1;
        wake = sink_waiting && index == emitted;
      }
      if (wake) slot_ready.notify_one();
    }
    return true;
  };

  const auto quit_all = [&] {
    {
      std::lock_guard lock(mutex);
      quit = true;
    }
    slot_free.notify_all();
    slot_ready.notify_all();
  };
  // Workers 1..threads-1; the calling thread is worker 0 (below).
  const auto worker = [&](int t) {
    Solver& solver = solvers[static_cast<std::size_t>(t)];
    Cooperation state = scenario.state;
    Result result;
    JointVector q;
    while (true) {
      std::size_t begin = 0, end = 0;
      {
        std::unique_lock lock(mutex);
        const auto can_go = [&] { return quit || next >= total || can_take(); };
        if (!can_go()) {
          ++workers_waiting;
          slot_free.wait(lock, can_go);
          --workers_waiting;
        }
        if (!take_run(begin, end)) return;
      }
      if (!solve_run(solver, state, result, q, begin, end)) return;
    }
  };
  std::vector<std::thread> workers;
  start_workers(workers, threads - 1, worker, quit_all);

  std::exception_ptr error;
  try {
    Cooperation state = scenario.state;
    Result result;
    JointVector q;
    while (emitted < total) {
      std::size_t count = 0;  // consecutive ready slots from `emitted`
      std::size_t begin = 0, end = 0;
      bool took = false;
      {
        std::unique_lock lock(mutex);
        while (count < window && emitted + count < total && ready[(emitted + count) % window] != 0) ++count;
        if (count == 0 && !quit) {
          took = take_run(begin, end);
          if (!took) {
            // Every pose up to the window is being solved by a worker: wait for the next one.
            const auto can_go = [&] { return quit || ready[emitted % window] != 0; };
            sink_waiting = true;
            slot_ready.wait(lock, can_go);
            sink_waiting = false;
            continue;
          }
        }
        if (count == 0 && !took) break;  // stopped
      }
      if (took) {
        if (!solve_run(solvers[0], state, result, q, begin, end)) break;
        continue;
      }
      // These slots are this thread's until they are marked free again.
      for (std::size_t k = 0; k < count; ++k) sink(ring[(emitted + k) % window]);
      bool wake = false;
      {
        std::lock_guard lock(mutex);
        for (std::size_t k = 0; k < count; ++k) ready[(emitted + k) % window] = 0;
        emitted += count;
        wake = workers_waiting > 0;
      }
      if (wake) slot_free.notify_all();
      if (options.progress) options.progress(emitted, total);
      if (stopped()) break;
    }
  } catch (...) {
    error = std::current_exception();
  }
  {
    std::lock_guard lock(mutex);
    quit = true;
  }
  slot_free.notify_all();
  for (std::thread& w : workers) w.join();
  if (error) std::rethrow_exception(error);
  return emitted;
}

}  // namespace ftforce::analysis
