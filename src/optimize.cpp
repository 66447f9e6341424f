// optimize.cpp — the configuration search of ftforce/optimize.hpp: sampling of the self-motion
// (or the IK branches), evaluation of every fault set by the Solver, golden-section refinement.
// Room: optimize. Reads scenario, ik, kinematics, solver, analysis; writes nothing else.
#include "ftforce/optimize.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/kinematics.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ftforce::optimize {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Two configurations are one when every joint is within this (rad, m); revolute joints
// compared modulo 2 pi (the same arm pose, so the same objective).
constexpr double kSameConfiguration = 1e-6;

// The measures' rule, shared by the search (Solver results) and measures() (a Report).
class Accumulator {
 public:
  void add(Status status, double final_jump, double jump_at_fault) {
    double final_value = final_jump;
    double at_fault = jump_at_fault;
    if (status < Status::Ok) {
      final_value = at_fault = kInf;  // no answer: the worst there is
    } else if (status == Status::OverTorqueLimit) {
      final_value = jump_at_fault;  // over the motors' limits: no recovery
    }
    m_.worst_final_jump = std::max(m_.worst_final_jump, final_value);
    m_.worst_jump_at_fault = std::max(m_.worst_jump_at_fault, at_fault);
    finals_.push_back(final_value);
  }
  void fail() {
    m_.worst_final_jump = m_.worst_jump_at_fault = kInf;
    finals_.push_back(kInf);
  }
  // The mean summed in ascending order: the same bits whatever order the fault sets came in
  // (a `faults` document has them ranked).
  [[nodiscard]] Measures result() {
    Measures m = m_;
    std::sort(finals_.begin(), finals_.end());
    double sum = 0.0;
    for (double v : finals_) sum += v;
    m.mean_final_jump = finals_.empty() ? 0.0 : sum / static_cast<double>(finals_.size());
    return m;
  }

 private:
  Measures m_;
  std::vector<double> finals_;
};

bool close(double a, double b) {
  if (a == b) return true;  // both infinite too
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  return std::abs(a - b) <= 1e-9 * (1.0 + std::max(std::abs(a), std::abs(b)));
}

double wrapped(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

bool same_configuration(const Chain& chain, const JointVector& a, const JointVector& b) {
  for (int i = 0; i < a.size(); ++i) {
    double d = a[i] - b[i];
    if (chain.joint(i).type == JointType::Revolute) d = wrapped(d);
    if (std::abs(d) > kSameConfiguration) return false;
  }
  return true;
}

// The 2 pi copy of q nearest to `given` within the limits, joint by joint: the same arm pose
// (so the same objective), written as a user expects it.
JointVector nearest_copy(const Chain& chain, JointVector q, const JointVector& given) {
  const double turn = 2.0 * std::numbers::pi;
  for (int i = 0; i < q.size(); ++i) {
    const Joint& joint = chain.joint(i);
    if (joint.type != JointType::Revolute) continue;
    const double shifted = q[i] + turn * std::round((given[i] - q[i]) / turn);
    for (double candidate : {shifted, shifted - turn, shifted + turn}) {
      if (candidate >= joint.q_min && candidate <= joint.q_max &&
          std::abs(candidate - given[i]) < std::abs(q[i] - given[i])) {
        q[i] = candidate;
      }
    }
  }
  return q;
}

// Solves every fault set by one strategy at a configuration, from a cold start (as a fresh
// Solver would: the numbers are those analysis::run gives at that q).
class Evaluator {
 public:
  Evaluator(const Scenario& scenario, const std::vector<FaultSet>& faults, Strategy strategy)
      : solver_(scenario.chain, scenario.task, scenario.options),
        state_(scenario.state),
        faults_(faults),
        strategy_(strategy),
        unreachable_is_error_(scenario.unreachable_is_error) {}

  Measures operator()(const JointVector& q) {
    Accumulator sum;
    solver_.forget_warm_starts();
    state_.q = q;
    if (solver_.set_state(state_) < Status::Ok ||
        (unreachable_is_error_ && report::force_unreachable(state_.manipulator_force, solver_.manipulator_force()))) {
      sum.fail();
      return sum.result();
    }
    for (const FaultSet& fault : faults_) {
      const Status status = solver_.solve(fault, strategy_, result_);
      sum.add(status, result_.final_jump_norm, result_.jump_at_fault_norm);
    }
    return sum.result();
  }

 private:
  Solver solver_;
  Cooperation state_;
  const std::vector<FaultSet>& faults_;
  Strategy strategy_;
  bool unreachable_is_error_;
  Result result_;
};

// a before b: the least objective, then the least other measure, then the nearest to `given`.
struct Order {
  Objective objective;
  const JointVector& given;
  bool operator()(const Sample& a, const Sample& b) const {
    const double pa = a.measures.value(objective), pb = b.measures.value(objective);
    if (!close(pa, pb)) return pa < pb;
    const double oa = a.measures.other(objective), ob = b.measures.other(objective);
    if (!close(oa, ob)) return oa < ob;
    return (a.q - given).norm() < (b.q - given).norm();
  }
};

// The free joints by how much they move along the self-motion at q, most first: the norms of
// the rows of a basis of the null space of the kept rows of the Jacobian (free joints only).
// Joints without range are left out (they cannot parameterise).
std::vector<int> parameter_joints(const Chain& chain, const JointVector& q, IkMode mode, const FaultSet& held) {
  const Jacobian j = jacobian(chain, Eigen::VectorXd(q), Frame::Base);
  std::vector<int> free;
  for (int i = 0; i < chain.dof(); ++i) {
    if (!held.contains(i)) free.push_back(i);
  }
  const int rows = mode == IkMode::Pose ? 6 : 3;
  Eigen::MatrixXd a(rows, static_cast<Eigen::Index>(free.size()));
  for (std::size_t c = 0; c < free.size(); ++c) a.col(static_cast<Eigen::Index>(c)) = j.col(free[c]).head(rows);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  int rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k) rank += s[k] > 1e-9 * std::max(1.0, s[0]) ? 1 : 0;
  const Eigen::MatrixXd null = svd.matrixV().rightCols(a.cols() - rank);
  std::vector<std::pair<double, int>> ranked;
  for (std::size_t c = 0; c < free.size(); ++c) {
    const Joint& joint = chain.joint(free[c]);
    if (!(joint.q_max > joint.q_min)) continue;
    const double n = null.cols() > 0 ? null.row(static_cast<Eigen::Index>(c)).norm() : 0.0;
    ranked.emplace_back(-std::round(n * 1e9), free[c]);  // rounded: no order from the last bits
  }
  std::stable_sort(ranked.begin(), ranked.end());
  std::vector<int> joints;
  for (const auto& r : ranked) joints.push_back(r.second);
  return joints;
}

// The range a parameter joint is sampled over: its limits, +-pi where it has none.
void sample_range(const Joint& joint, double& lo, double& hi) {
  lo = std::isfinite(joint.q_min) ? joint.q_min : -std::numbers::pi;
  hi = std::isfinite(joint.q_max) ? joint.q_max : std::numbers::pi;
}

void check(const Options& o) {
  if (o.parameters < 1 || o.parameters > kMaxDof) throw std::invalid_argument("optimize: parameters must be 1..kMaxDof");
  if (o.grid < 2 || o.grid > 100000) throw std::invalid_argument("optimize: grid must be 2..100000");
  if (o.branches < 1 || o.branches > 4096) throw std::invalid_argument("optimize: branches must be 1..4096");
  if (o.attempts < 1 || o.attempts > 100000) throw std::invalid_argument("optimize: attempts must be 1..100000");
  if (o.refine < 0 || o.refine > 1000) throw std::invalid_argument("optimize: refine must be 0..1000");
  if (o.refine_steps < 0 || o.refine_steps > 200) throw std::invalid_argument("optimize: refine_steps must be 0..200");
}

}  // namespace

const char* to_string(Objective objective) noexcept {
  switch (objective) {
    case Objective::WorstFinalJump: return "worst_final_jump";
    case Objective::WorstJumpAtFault: return "worst_jump_at_fault";
    case Objective::MeanFinalJump: return "mean_final_jump";
  }
  return "unknown";
}

Objective parse_objective(std::string_view text) {
  for (Objective o : {Objective::WorstFinalJump, Objective::WorstJumpAtFault, Objective::MeanFinalJump}) {
    if (text == to_string(o)) return o;
  }
  throw std::invalid_argument("not one of: worst_final_jump, worst_jump_at_fault, mean_final_jump");
}

double Measures::value(Objective objective) const noexcept {
  switch (objective) {
    case Objective::WorstFinalJump: return worst_final_jump;
    case Objective::WorstJumpAtFault: return worst_jump_at_fault;
    case Objective::MeanFinalJump: return mean_final_jump;
  }
  return kInf;
}

double Measures::other(Objective objective) const noexcept {
  return objective == Objective::WorstJumpAtFault ? worst_final_jump : worst_jump_at_fault;
}

Measures measures(const report::Report& report, Strategy strategy) {
  Accumulator sum;
  if (report.status < Status::Ok) {
    sum.fail();
    return sum.result();
  }
  for (const report::FaultReport& f : report.faults) {
    bool found = false;
    for (const Result& r : f.results) {
      if (r.strategy != strategy) continue;
      sum.add(r.status, r.final_jump_norm, r.jump_at_fault_norm);
      found = true;
      break;
    }
    if (!found) throw std::invalid_argument(std::string("the report has no result of strategy ") + to_string(strategy));
  }
  return sum.result();
}

Outcome search(const Scenario& scenario, const Options& options) {
  check(options);
  if (scenario.state.manipulator_force.size() == 0) {
    throw std::invalid_argument(
        "manipulator.torque: optimize needs manipulator.force (the torques are J_task^T F at each configuration)");
  }
  const Chain& chain = scenario.chain;
  const int n = chain.dof();
  Outcome out;
  out.objective = options.objective;
  out.strategy = options.strategy;
  if (scenario.pose) {
    out.target = scenario.pose->target;
    out.mode = scenario.pose->position_only ? IkMode::Position : IkMode::Pose;
    out.held = scenario.pose->keep;
  } else {
    out.target = tool_pose(chain, Eigen::VectorXd(scenario.state.q));
  }
  const int rows = out.mode == IkMode::Pose ? 6 : 3;
  out.redundancy = n - out.held.size() - rows;
  const JointVector& given = scenario.state.q;
  Evaluator evaluate(scenario, scenario.faults, options.strategy);
  const Order before{options.objective, given};

  auto add_sample = [&](const JointVector& q, bool refined) -> Sample& {
    const JointVector copy = nearest_copy(chain, q, given);
    out.samples.push_back(Sample{copy, evaluate(copy), refined, -1});
    (refined ? out.refinements : out.sampled) += 1;
    return out.samples.back();
  };
  out.given = add_sample(given, false);

  IkOptions ik_options;
  ik_options.mode = out.mode;
  ik_options.time_budget = 0.0;
  ik_options.seed = options.seed;
  const bool redundant = out.redundancy > 0;
  ik_options.max_attempts = redundant ? options.attempts : 8 * options.attempts;
  IkSolver sampler(chain, ik_options);
  ik_options.max_attempts = 1;  // refinement: only the seeded attempt, so it stays on its branch
  IkSolver refiner(chain, ik_options);
  // Restarts from random points: an attempt that has not converged in 30 iterations rarely
  // does (damped steps from far away), and the next point is cheaper than more iterations.
  ik_options.max_iterations = 30;
  IkSolver explorer(chain, ik_options);

  // A 6-joint arm's branches come with 2 pi copies (joints of +-360 deg): room for them.
  std::vector<IkResult> found(static_cast<std::size_t>(redundant ? options.branches : 8 * options.branches));
  // The distinct answers of one solve_distinct, without 2 pi copies of one another.
  auto distinct_answers = [&](const JointVector& seed, const FaultSet& held) {
    std::vector<JointVector> answers;
    const int k = sampler.solve_distinct(out.target, seed, held, found, 1e-3);
    for (int i = 0; i < k; ++i) {
      const JointVector& q = found[static_cast<std::size_t>(i)].q;
      bool copy = false;
      for (const JointVector& a : answers) copy = copy || same_configuration(chain, a, q);
      if (!copy) answers.push_back(nearest_copy(chain, q, given));
    }
    return answers;
  };

  if (redundant) {
    std::vector<int> joints = parameter_joints(chain, given, out.mode, out.held);
    if (joints.size() > static_cast<std::size_t>(options.parameters)) joints.resize(static_cast<std::size_t>(options.parameters));
    out.samples.front().parameter = joints.front();
    std::vector<double> steps(static_cast<std::size_t>(n), 0.0), los(static_cast<std::size_t>(n)), his(static_cast<std::size_t>(n));
    IkResult r;
    std::vector<double> range_lo, range_hi;
    analysis::sample_ranges(chain, range_lo, range_hi);
    std::size_t stream = 0;
    for (int p : joints) {
      FaultSet held = out.held;
      held.add(p);
      double& lo = los[static_cast<std::size_t>(p)];
      double& hi = his[static_cast<std::size_t>(p)];
      sample_range(chain.joint(p), lo, hi);
      const double step = (hi - lo) / (options.grid - 1);
      steps[static_cast<std::size_t>(p)] = step;
      // Along the grid: each answer of the previous value continued (one attempt from it, so a
      // branch is followed), and restarts for the branches not met yet.
      std::vector<JointVector> previous;
      for (int g = 0; g < options.grid; ++g) {
        const double value = g == options.grid - 1 ? hi : lo + step * g;
        std::vector<JointVector> here;
        auto keep = [&](const JointVector& q) {
          for (const JointVector& h : here) {
            if (same_configuration(chain, h, q)) return;
          }
          here.push_back(q);
          add_sample(q, false).parameter = p;
        };
        for (JointVector seed : previous) {
          seed[p] = value;
          if (refiner.solve(out.target, seed, held, r) == IkStatus::Ok) keep(r.q);
        }
        JointVector seed = given;
        seed[p] = value;
        if (refiner.solve(out.target, seed, held, r) == IkStatus::Ok) keep(r.q);
        // Restarts, each from its own point of the seeded stream (every grid value its own
        // points: a branch one value misses, another may meet and the continuation follow).
        for (int k = 0; k < options.attempts; ++k) {
          seed = analysis::sample_pose(range_lo, range_hi, options.seed, stream++);
          for (int i = 0; i < n; ++i) {
            if (held.contains(i)) seed[i] = i == p ? value : given[i];
          }
          if (explorer.solve(out.target, seed, held, r) == IkStatus::Ok) keep(r.q);
        }
        previous = here;
      }
    }
    // Refinement: golden section over the joint a sample was found by, one grid step either side
    // of each of the best distinct samples, from that sample (the given q is among them).
    std::vector<Sample> seeds;
    std::vector<Sample> sorted = out.samples;
    std::stable_sort(sorted.begin(), sorted.end(), before);
    for (const Sample& s : sorted) {
      if (static_cast<int>(seeds.size()) >= options.refine) break;
      if (!std::isfinite(s.measures.value(options.objective))) break;
      bool near = false;
      for (const Sample& t : seeds) near = near || (t.q - s.q).cwiseAbs().maxCoeff() < 1e-2;
      if (!near) seeds.push_back(s);
    }
    for (const Sample& s : seeds) {
      const int p = s.parameter;
      FaultSet held = out.held;
      held.add(p);
      auto at = [&](double value) {
        JointVector seed = s.q;
        seed[p] = value;
        if (refiner.solve(out.target, seed, held, r) != IkStatus::Ok) return kInf;
        Sample& added = add_sample(r.q, true);
        added.parameter = p;
        return added.measures.value(options.objective);
      };
      const double step = steps[static_cast<std::size_t>(p)];
      double a = std::max(los[static_cast<std::size_t>(p)], s.q[p] - step);
      double b = std::min(his[static_cast<std::size_t>(p)], s.q[p] + step);
      const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
      double c = b - ratio * (b - a), d = a + ratio * (b - a);
      double fc = options.refine_steps > 0 ? at(c) : kInf, fd = options.refine_steps > 0 ? at(d) : kInf;
      for (int k = 2; k < options.refine_steps; ++k) {
        if (fc <= fd) {
          b = d, d = c, fd = fc;
          c = b - ratio * (b - a);
          fc = at(c);
        } else {
          a = c, c = d, fc = fd;
          d = a + ratio * (b - a);
          fd = at(d);
        }
      }
    }
  } else {
    for (const JointVector& q : distinct_answers(given, out.held)) add_sample(q, false);
  }

  // The branches around the best sample (each evaluated, and a candidate), then the choice.
  auto choose = [&] {
    const Sample* best = &out.samples.front();
    for (const Sample& s : out.samples) {
      if (before(s, *best)) best = &s;
    }
    return *best;
  };
  const Sample best = choose();
  FaultSet branch_held = out.held;
  if (best.parameter >= 0) branch_held.add(best.parameter);
  std::vector<JointVector> branch_q = distinct_answers(best.q, branch_held);
  bool has_best = false;
  for (const JointVector& q : branch_q) has_best = has_best || same_configuration(chain, q, best.q);
  if (!has_best) branch_q.push_back(best.q);
  // A physical order (revolute joints wrapped to (-pi, pi]), so that a branch's number does not
  // depend on the order the restarts found them.
  auto key = [&](const JointVector& q) {
    std::vector<double> k(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      k[static_cast<std::size_t>(i)] = chain.joint(i).type == JointType::Revolute ? wrapped(q[i]) : q[i];
    }
    return k;
  };
  std::stable_sort(branch_q.begin(), branch_q.end(),
                   [&](const JointVector& a, const JointVector& b) { return key(a) < key(b); });
  for (const JointVector& q : branch_q) {
    if (same_configuration(chain, q, best.q)) {
      out.branches.push_back(best);
    } else {
      Sample& added = add_sample(q, false);
      added.parameter = best.parameter;
      out.branches.push_back(added);
    }
  }
  out.chosen = choose();
  out.parameter_joint = out.chosen.parameter;
  for (std::size_t b = 0; b < out.branches.size(); ++b) {
    if (same_configuration(chain, out.branches[b].q, out.chosen.q)) out.chosen_branch = static_cast<int>(b);
  }
  out.objective_min = kInf;
  out.objective_max = -kInf;
  for (const Sample& s : out.samples) {
    const double v = s.measures.value(options.objective);
    if (!std::isfinite(v)) continue;
    out.objective_min = std::min(out.objective_min, v);
    out.objective_max = std::max(out.objective_max, v);
  }
  if (!(out.objective_min <= out.objective_max)) out.objective_min = out.objective_max = kInf;

  // The `faults` document at the chosen q, by the library code `ftforce faults` runs.
  Scenario at_chosen = scenario;
  at_chosen.state.q = out.chosen.q;
  if (std::find(at_chosen.strategies.begin(), at_chosen.strategies.end(), options.strategy) == at_chosen.strategies.end()) {
    at_chosen.strategies.push_back(options.strategy);  // the strategy judged is in the document
  }
  out.faults = analysis::run(at_chosen);
  analysis::rank_faults(out.faults);
  return out;
}

}  // namespace ftforce::optimize
