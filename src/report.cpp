// report.cpp — Results to JSON (nlohmann), fixed-width text and CSV (see report.hpp; the
// formats are documented in docs/scenario-format.md). The runs that produce them are in
// analysis.cpp: report formats, it does not solve.
#include "ftforce/report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace ftforce::report {
namespace {

using Json = nlohmann::ordered_json;

bool bit(std::uint32_t mask, int i) { return ((mask >> i) & 1u) != 0; }

// Short form for messages: 6 significant digits.
std::string short_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) value = 0.0;  // -0 reads as a sign error (a limit [0, 0] negated)
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

// Fixed 4 decimals for tables; a value that rounds to zero prints without a sign.
std::string fixed(double value) {
  if (std::isinf(value)) return "none";
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << value;
  std::string text = out.str();
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

const char* component_unit(Component c) {
  return static_cast<int>(c) < static_cast<int>(Component::Mx) ? "N" : "N m";
}

const char* joint_unit(JointType type) { return type == JointType::Revolute ? "N m" : "N"; }

std::string joint_label(const Report& r, int i) { return std::to_string(r.task.joints[static_cast<std::size_t>(i)] + 1); }

std::string status_name(Status status) { return to_string(status); }

// ---- JSON -----------------------------------------------------------------------------------

// -0 is written as 0: a negated zero limit or a zero change is not negative.
Json finite_or_null(double value) { return std::isfinite(value) ? Json(value == 0.0 ? 0.0 : value) : Json(nullptr); }

template <class Vector>
Json numbers(const Vector& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(finite_or_null(v[i]));
  return out;
}

// A task-joint vector with null for the locked joints.
template <class Vector>
Json joint_numbers(const Vector& v, std::uint32_t locked) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out.push_back(bit(locked, static_cast<int>(i)) ? Json(nullptr) : finite_or_null(v[i]));
  }
  return out;
}

Json flags(std::uint32_t mask, int count) {
  Json out = Json::array();
  for (int i = 0; i < count; ++i) out.push_back(bit(mask, i));
  return out;
}

Json strategy_json(const Report& report, const Result& r, const std::string& message) {
  const int m = static_cast<int>(report.task.components.size());
  const int nt = static_cast<int>(report.task.joints.size());
  Json out;
  if (r.status < Status::Ok) {
    // No answer: its status and why, nothing else (docs/scenario-format.md).
    out["status"] = status_name(r.status);
    out["message"] = message;
    return out;
  }
  out["torque"] = joint_numbers(r.torque, r.locked);
  out["torque_change"] = joint_numbers(r.torque_change, r.locked);
  out["manipulator_force"] = numbers(r.manipulator_force);
  out["human_force"] = numbers(r.human_force);
  out["human_change"] = numbers(r.human_change);
  out["final_jump"] = numbers(r.final_jump);
  out["final_jump_norm"] = r.final_jump_norm;
  out["human_saturated"] = flags(r.human_saturated, m);
  out["status"] = status_name(r.status);
  out["torque_violation"] = flags(r.torque_violation, nt);
  if (r.strategy == Strategy::Optimal) {
    out["active"] = {{"human", flags(r.human_active, m)}, {"joints", flags(r.torque_active, nt)}};
    out["iterations"] = r.iterations;
    out["torque_bound"] = r.motor_torque_bounded ? "motor" : "task";
  }
  return out;
}

Json weights_json(const Report& r) {
  Json out = Json::array();
  for (std::size_t i = 0; i < r.task.components.size(); ++i) {
    out.push_back(i < r.task.weights.size() ? r.task.weights[i] : 1.0);
  }
  return out;
}

Json locked_json(const FaultSet& faults) {
  Json locked = Json::array();
  for (int j : faults.joints()) locked.push_back(j + 1);
  return locked;
}

Json summary_json(const FaultSummary& s) {
  Json out;
  out["fault_sets"] = s.fault_sets;
  out["worst_jump_at_fault"] = s.has_worst_jump ? Json{{"locked", locked_json(s.worst_jump_locked)},
                                                       {"norm", finite_or_null(s.worst_jump_at_fault)}}
                                                 : Json(nullptr);
  Json strategies = Json::object();
  for (const StrategySummary& k : s.strategies) {
    Json entry;
    entry["recoverable"] = k.recoverable;
    entry["degraded"] = k.degraded;
    entry["over_torque_limit"] = k.over_torque_limit;
    entry["failed"] = k.failed;
    entry["worst"] = k.has_worst ? Json{{"locked", locked_json(k.worst)},
                                        {"final_jump_norm", finite_or_null(k.worst_final_jump)}}
                                 : Json(nullptr);
    strategies[to_string(k.strategy)] = entry;
  }
  out["strategies"] = strategies;
  return out;
}

Json report_json(const Report& r) {
  Json out;
  out["robot"] = r.robot;
  if (!r.source.empty()) out["source"] = r.source;
  out["frame"] = to_string(r.task.frame);
  Json components = Json::array();
  for (Component c : r.task.components) components.push_back(to_string(c));
  out["components"] = components;
  Json joints = Json::array();
  for (int j : r.task.joints) joints.push_back(j + 1);
  out["joints"] = joints;
  out["joint_names"] = r.joint_names;
  Json joint_types = Json::array();
  for (JointType type : r.joint_types) joint_types.push_back(to_string(type));
  out["joint_types"] = joint_types;  // the unit of each torque: N m (revolute) or N (prismatic)
  out["task_force"] = numbers(r.task_force);
  out["manipulator_force"] = numbers(r.manipulator_force);
  out["human_force"] = numbers(r.human_force);
  out["human_limit"] = {{"min", numbers(r.human_min)}, {"max", numbers(r.human_max)}};
  out["torque"] = numbers(r.torque);
  out["gravity_torque"] = r.motor_torque_bounded ? numbers(r.gravity_torque) : Json(nullptr);
  out["torque_limit"] = {{"min", numbers(r.torque_min)}, {"max", numbers(r.torque_max)}};
  out["torque_bound"] = r.motor_torque_bounded ? "motor" : "task";
  out["rank"] = r.rank;
  out["condition_number"] = finite_or_null(r.condition_number);
  out["task_force_residual"] = numbers(r.task_force_residual);
  out["prefer"] = to_string(r.prefer);
  out["weights"] = weights_json(r);
  out["tolerances"] = {{"jump", r.jump_tolerance}, {"tie", r.tie_tolerance}, {"bound", kBoundTolerance}};
  out["status"] = status_name(r.status);
  if (r.status < Status::Ok) {
    // The state before the fault has no answer: its numbers are null, and why is said.
    out["message"] = r.message;
    for (const char* key : {"task_force", "manipulator_force", "human_force", "torque", "gravity_torque"}) {
      out[key] = nullptr;
    }
    out["rank"] = nullptr;
  }
  Json faults = Json::array();
  for (const FaultReport& f : r.faults) {
    Json fault;
    Json locked = Json::array();
    for (int j : f.faults.joints()) locked.push_back(j + 1);
    fault["locked"] = locked;
    if (!f.results.empty()) {
      const Result& first = f.results.front();
      const bool answered = r.status >= Status::Ok && first.status != Status::InvalidInput &&
                            first.status != Status::NoState;
      fault["rank"] = answered ? Json(first.rank_after) : Json(nullptr);
      fault["condition_number"] = answered ? finite_or_null(f.condition_number) : Json(nullptr);
      fault["jump_at_fault"] = answered ? numbers(first.jump_at_fault) : Json(nullptr);
      fault["jump_at_fault_norm"] = answered ? finite_or_null(first.jump_at_fault_norm) : Json(nullptr);
    }
    Json strategies = Json::object();
    for (std::size_t k = 0; k < f.results.size(); ++k) {
      const std::string message = k < f.messages.size() ? f.messages[k] : std::string{};
      strategies[to_string(f.results[k].strategy)] = strategy_json(r, f.results[k], message);
    }
    fault["strategies"] = strategies;
    faults.push_back(fault);
  }
  out["faults"] = faults;
  out["warnings"] = r.warnings;
  if (r.summary) out["summary"] = summary_json(*r.summary);
  return out;
}

// ---- table -------------------------------------------------------------------------------------

constexpr int kLabelWidth = 26;
constexpr int kColumnWidth = 15;

class TextTable {
 public:
  explicit TextTable(std::ostringstream& out) : out_(out) {}
  void row(const std::string& label, const std::vector<std::string>& cells) {
    out_ << std::left << std::setw(kLabelWidth) << label << std::right;
    for (const std::string& cell : cells) out_ << std::setw(kColumnWidth) << cell;
    out_ << "\n";
  }

 private:
  std::ostringstream& out_;
};

std::vector<std::string> component_headers(const Report& r) {
  std::vector<std::string> out;
  for (Component c : r.task.components) out.push_back(std::string(to_string(c)) + " (" + component_unit(c) + ")");
  return out;
}

std::vector<std::string> joint_headers(const Report& r) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < r.task.joints.size(); ++i) {
    out.push_back("joint " + std::to_string(r.task.joints[i] + 1) + " (" + joint_unit(r.joint_types[i]) + ")");
  }
  return out;
}

template <class Vector>
std::vector<std::string> cells(const Vector& v, std::uint32_t locked = 0) {
  std::vector<std::string> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(bit(locked, static_cast<int>(i)) ? "locked" : fixed(v[i]));
  return out;
}

std::vector<std::string> yes_no(std::uint32_t mask, int count, std::uint32_t locked = 0) {
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) out.push_back(bit(locked, i) ? "locked" : (bit(mask, i) ? "yes" : "no"));
  return out;
}

bool has_weights(const Report& r) {
  for (double w : r.task.weights) {
    if (w != 1.0) return true;
  }
  return false;
}

std::string weights_text(const Report& r) {
  std::string text;
  for (std::size_t i = 0; i < r.task.components.size(); ++i) {
    if (i > 0) text += ", ";
    text += short_number(i < r.task.weights.size() ? r.task.weights[i] : 1.0);
  }
  return "W = diag(" + text + ")";
}

// The unit of a jump norm ||W dF||: a single unit when the task has one and no weights;
// otherwise the weights, which decide what the norm means.
std::string norm_unit(const Report& r) {
  bool force = false, moment = false;
  for (Component c : r.task.components) (static_cast<int>(c) < static_cast<int>(Component::Mx) ? force : moment) = true;
  if (has_weights(r)) return "(weighted, " + weights_text(r) + ")";
  if (force && moment) return "(unweighted: N and N m added, set task.weights)";
  return force ? "N" : "N m";
}

std::string locked_text(const FaultSet& faults) {
  const std::vector<int> joints = faults.joints();
  std::string text = joints.size() == 1 ? "joint " : "joints ";
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(joints[i] + 1);
  }
  return text + " locked";
}

std::string condition_text(double value) { return std::isnan(value) ? "none" : short_number(value); }

// ---- CSV ---------------------------------------------------------------------------------------

std::string csv_bool(bool value) { return value ? "true" : "false"; }

// A field quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A finite number, or the empty field (no bound, does not apply).
std::string csv_number_or_empty(double value) { return std::isfinite(value) ? exact_number(value) : std::string{}; }

template <class Vector>
void csv_comment(std::ostringstream& out, const std::string& name, const Vector& v) {
  out << "# " << name;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << "," << csv_number_or_empty(v[i]);
  out << "\n";
}

// The state before the fault and the warnings, as comment lines before the header, so that
// a CSV file can be read alone (docs/scenario-format.md).
void csv_preamble(std::ostringstream& out, const Report& r) {
  out << "# ftforce solve: the state before the fault (comment lines), then a header and one row per fault and "
         "strategy\n";
  out << "# robot," << csv_field(r.robot) << "\n";
  if (!r.source.empty()) out << "# source," << csv_field(r.source) << "\n";
  out << "# frame," << to_string(r.task.frame) << "\n";
  out << "# components";
  for (Component c : r.task.components) out << "," << to_string(c);
  out << "\n# joints";
  for (int j : r.task.joints) out << "," << (j + 1);
  out << "\n# joint_names";
  for (const std::string& name : r.joint_names) out << "," << csv_field(name);
  out << "\n";
  csv_comment(out, "task_force", r.task_force);
  csv_comment(out, "manipulator_force", r.manipulator_force);
  csv_comment(out, "task_force_residual", r.task_force_residual);
  csv_comment(out, "human_force", r.human_force);
  csv_comment(out, "human_limit_min", r.human_min);
  csv_comment(out, "human_limit_max", r.human_max);
  csv_comment(out, "torque", r.torque);
  if (r.motor_torque_bounded) csv_comment(out, "gravity_torque", r.gravity_torque);
  csv_comment(out, "torque_limit_min", r.torque_min);
  csv_comment(out, "torque_limit_max", r.torque_max);
  out << "# torque_bound," << (r.motor_torque_bounded ? "motor" : "task") << "\n";
  out << "# rank," << r.rank << "\n";
  out << "# condition_number," << csv_number_or_empty(r.condition_number) << "\n";
  out << "# prefer," << to_string(r.prefer) << "\n";
  for (const std::string& w : r.warnings) out << "# warning," << csv_field(w) << "\n";
}

}  // namespace

Report make_report(const Solver& solver, const Cooperation& state, std::string robot) {
  Report r;
  r.robot = std::move(robot);
  r.task = solver.task();
  for (int j : r.task.joints) {
    r.joint_types.push_back(solver.chain().joint(j).type);
    r.joint_names.push_back(solver.chain().joint(j).name);
  }
  r.human_min = state.human_min;
  r.human_max = state.human_max;
  r.torque_min = solver.torque_min();
  r.torque_max = solver.torque_max();
  r.motor_torque_bounded = solver.motor_torque_bounded();
  r.prefer = solver.options().prefer;
  r.jump_tolerance = solver.options().jump_tolerance;
  r.tie_tolerance = solver.options().tie_tolerance;
  if (solver.has_state()) {
    r.task_force = solver.task_force();
    r.manipulator_force = solver.manipulator_force();
    r.human_force = solver.human_force();
    r.torque = solver.torque();
    r.gravity_torque = solver.gravity_torque();
    r.rank = solver.rank();
    r.condition_number = solver.condition_number();
    // What the arm makes of the given force is P J^T F_given = P tau; the rest is lost.
    r.task_force_residual.setZero(static_cast<Eigen::Index>(r.task.components.size()));
    if (state.manipulator_force.size() == r.task_force_residual.size()) {
      r.task_force_residual = state.manipulator_force - r.manipulator_force;
      r.force_unreachable = force_unreachable(state.manipulator_force, r.manipulator_force);
    }
  }
  return r;
}

bool force_unreachable(const TaskVector& given, const TaskVector& made) {
  return given.size() == made.size() && (given - made).norm() > kResidualTolerance * given.norm();
}

std::string unreachable_force_problem(const Report& r) {
  if (!r.force_unreachable) return {};
  std::string residual, made;
  for (Eigen::Index i = 0; i < r.task_force_residual.size(); ++i) {
    residual += (i ? ", " : "") + short_number(r.task_force_residual[i]);
    made += (i ? ", " : "") + short_number(r.manipulator_force[i]);
  }
  return "manipulator.force: the arm cannot make this force at this pose (J_task has rank " + std::to_string(r.rank) +
         " for " + std::to_string(r.task_force_residual.size()) +
         (r.task_force_residual.size() == 1 ? " component" : " components") +
         "): the residual F - P J^T F = [" + residual + "] (norm " + short_number(r.task_force_residual.norm()) +
         ") is lost; the manipulator force used is P J^T F = [" + made + "]";
}

std::string exact_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) value = 0.0;  // no "-0"
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string locked_label(const FaultSet& faults) {
  std::string text;
  for (int j : faults.joints()) {
    if (!text.empty()) text += '+';
    text += std::to_string(j + 1);
  }
  return text;
}

std::string explain(const Solver& solver, const Cooperation& state, Status status, const FaultSet* fault,
                    Strategy strategy) {
  std::string where;
  if (fault != nullptr) where = " (fault " + fault->to_string() + ", strategy " + to_string(strategy) + ")";
  const ForceTask& task = solver.task();
  switch (status) {
    case Status::InfeasibleBeforeFault: {
      std::string detail;
      // The human outside the limit before the fault (set_state's check).
      for (Eigen::Index i = 0; i < state.human_force.size() && detail.empty(); ++i) {
        if (i >= state.human_min.size() || i >= state.human_max.size()) break;
        const double h = state.human_force[i], lo = state.human_min[i], hi = state.human_max[i];
        if (h < lo || h > hi) {
          const Component c = task.components[static_cast<std::size_t>(i)];
          detail = std::string("the pre-fault human force ") + to_string(c) + " = " + short_number(h) + " " +
                   component_unit(c) + " is outside its limit [" + short_number(lo) + ", " + short_number(hi) + "]";
        }
      }
      // The motor torque outside its limit before the fault (what the optimal strategy needs).
      if (detail.empty() && solver.has_state()) {
        const TaskJointVector& tau = solver.torque();
        const TaskJointVector& g = solver.gravity_torque();
        for (Eigen::Index i = 0; i < tau.size() && detail.empty(); ++i) {
          const double motor = g[i] + tau[i];
          const double lo = solver.torque_min()[i], hi = solver.torque_max()[i];
          const double tol = 1e-9 * (1.0 + std::max(std::isfinite(lo) ? std::abs(lo) : 0.0, std::isfinite(hi) ? std::abs(hi) : 0.0));
          if (motor < lo - tol || motor > hi + tol) {
            const int joint = task.joints[static_cast<std::size_t>(i)];
            const char* unit = joint_unit(solver.chain().joint(joint).type);
            detail = "the pre-fault torque of joint " + std::to_string(joint + 1) + " (" +
                     (solver.motor_torque_bounded() ? "G + tau = " : "tau = ") + short_number(motor) + " " + unit +
                     ") is outside its limit [" + short_number(lo) + ", " + short_number(hi) + "] " + unit;
            if (fault != nullptr) {
              detail += "; the optimal strategy needs every motor torque within its limit before the fault";
            }
          }
        }
      }
      if (detail.empty()) detail = "the state before the fault already breaks a limit";
      return std::string(to_string(status)) + ": " + detail + where;
    }
    case Status::InvalidInput:
      return std::string(to_string(status)) +
             ": the solver rejected the input (a size, a value that is not finite, values so large that the "
             "forces or torques overflow, min > max, or a locked joint outside the task's joints)" + where;
    case Status::NoState:
      return std::string(to_string(status)) + ": solve() ran before a successful set_state()" + where;
    case Status::ForceUnreachable:
      return std::string(to_string(status)) +
             ": the arm cannot make manipulator.force at this pose, and the policy (on_unreachable: error, or "
             "strict) makes that no answer" + where;
    default:
      return std::string(to_string(status)) + where;
  }
}

// The warnings the numbers give (not the file): an unreachable force, poses near a singularity.
void add_diagnostic_warnings(Report& r) {
  if (r.force_unreachable) r.warnings.push_back(unreachable_force_problem(r));
  if (r.condition_number > kConditionWarning) {
    r.warnings.push_back("the pose is near a singularity: J_task has condition number " +
                         short_number(r.condition_number) + " (above " + short_number(kConditionWarning) +
                         "); the torques, forces and jumps are unreliable");
  }
  for (const FaultReport& f : r.faults) {
    if (f.condition_number > kConditionWarning) {
      r.warnings.push_back("fault " + f.faults.to_string() + ": Pk has condition number " +
                           short_number(f.condition_number) + " (above " + short_number(kConditionWarning) +
                           "), near a singularity; the answers for this fault are unreliable");
    }
  }
}

namespace {

// Names, sources and warnings are the input's bytes, not necessarily UTF-8 (yaml-cpp passes
// them through, file names are Latin-1 at times); dump() would throw type_error 316 on
// them. Invalid bytes become U+FFFD instead: the JSON stays valid and the rest exact.
std::string dump(const Json& json, int indent) {
  return json.dump(indent, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace

std::string to_json(const Report& report, int indent) { return dump(report_json(report), indent); }

std::string to_json(const std::vector<Report>& reports, int indent) {
  Json out = Json::array();
  for (const Report& r : reports) out.push_back(report_json(r));
  return dump(out, indent);
}

std::string to_table(const Report& r) {
  std::ostringstream out;
  TextTable table(out);
  const int m = static_cast<int>(r.task.components.size());
  const int nt = static_cast<int>(r.task.joints.size());
  std::string components, joints;
  for (Component c : r.task.components) {
    if (!components.empty()) components += ' ';
    components += to_string(c);
  }
  for (int i = 0; i < nt; ++i) {
    if (!joints.empty()) joints += ' ';
    joints += joint_label(r, i);
  }

  out << "robot     " << r.robot << "\n";
  if (!r.source.empty()) out << "scenario  " << r.source << "\n";
  out << "task      " << components << " in the " << to_string(r.task.frame) << " frame, produced by joints "
      << joints << " (rank " << r.rank << ", condition number " << condition_text(r.condition_number) << ")\n";
  out << "limits    torque limits bound " << (r.motor_torque_bounded ? "the motor torque G + tau + U" : "tau + U")
      << "; optimal prefers the " << to_string(r.prefer) << " to give way\n";
  out << "jumps     dF = F~ - F (after minus before); norms " << (has_weights(r) ? "||W dF||, " + weights_text(r) : "||dF||")
      << "\n";
  for (const std::string& w : r.warnings) out << "warning   " << w << "\n";
  out << "\n";
  if (r.status < Status::Ok) {
    out << "no answer " << r.message << "\n";
    for (const FaultReport& f : r.faults) out << "fault: " << locked_text(f.faults) << ": " << status_name(r.status) << "\n";
    return out.str();
  }

  table.row("before the fault", component_headers(r));
  table.row("  task force F", cells(r.task_force));
  table.row("  manipulator force", cells(r.manipulator_force));
  table.row("  residual (not made)", cells(r.task_force_residual));
  table.row("  human force", cells(r.human_force));
  table.row("  human limit min", cells(r.human_min));
  table.row("  human limit max", cells(r.human_max));
  out << "\n";
  table.row("", joint_headers(r));
  table.row("  torque tau", cells(r.torque));
  if (r.motor_torque_bounded) {
    table.row("  gravity torque G", cells(r.gravity_torque));
    // The quantity the limits bound.
    table.row("  motor torque G + tau", cells(r.gravity_torque + r.torque));
  }
  table.row("  torque limit min", cells(r.torque_min));
  table.row("  torque limit max", cells(r.torque_max));

  for (const FaultReport& f : r.faults) {
    out << "\n" << std::string(kLabelWidth + kColumnWidth * std::max(m, nt), '-') << "\n";
    out << "fault: " << locked_text(f.faults);
    if (!f.results.empty()) {
      out << " (rank " << f.results.front().rank_after << " after the fault, condition number "
          << condition_text(f.condition_number) << ")";
    }
    out << "\n";
    if (!f.results.empty()) {
      table.row("", component_headers(r));
      table.row("  jump at fault dF0", cells(f.results.front().jump_at_fault));
    }
    for (std::size_t k = 0; k < f.results.size(); ++k) {
      const Result& res = f.results[k];
      out << "\n  " << to_string(res.strategy) << ": " << status_name(res.status);
      if (res.status < Status::Ok) {
        out << " (no answer: " << (k < f.messages.size() ? f.messages[k] : std::string{}) << ")\n";
        continue;
      }
      out << "\n";
      table.row("", joint_headers(r));
      table.row("    torque tau + U", cells(res.torque, res.locked));
      table.row("    torque change U", cells(res.torque_change, res.locked));
      // Where the limits bound G + tau + U, print that, beside the flags that judge it.
      if (res.motor_torque_bounded) {
        table.row("    motor G + tau + U", cells(r.gravity_torque + res.torque, res.locked));
      }
      table.row("    torque violation", yes_no(res.torque_violation, nt));
      if (res.strategy == Strategy::Optimal) table.row("    torque at limit", yes_no(res.torque_active, nt, res.locked));
      table.row("", component_headers(r));
      table.row("    manipulator force", cells(res.manipulator_force));
      table.row("    human force", cells(res.human_force));
      table.row("    human change dh", cells(res.human_change));
      table.row("    human saturated", yes_no(res.human_saturated, m));
      if (res.strategy == Strategy::Optimal) table.row("    human at limit", yes_no(res.human_active, m));
      table.row("    final jump dF", cells(res.final_jump));
      out << "    final jump |dF| = " << fixed(res.final_jump_norm) << " " << norm_unit(r);
      if (res.strategy == Strategy::Optimal) {
        out << "   (" << res.iterations << " iterations, torque bound: "
            << (res.motor_torque_bounded ? "motor" : "task") << ")";
      }
      out << "\n";
    }
  }
  return out.str();
}

std::string to_ranking_table(const Report& r) {
  std::ostringstream out;
  out << "robot     " << r.robot << "\n";
  if (!r.source.empty()) out << "scenario  " << r.source << "\n";
  out << "jumps     " << (has_weights(r) ? "||W dF||, " + weights_text(r) : "||dF|| in " + norm_unit(r))
      << "; worst first\n";
  for (const std::string& w : r.warnings) out << "warning   " << w << "\n";
  if (r.status < Status::Ok) out << "no answer " << r.message << "\n";
  out << "\n";
  std::vector<Strategy> strategies;
  if (!r.faults.empty()) {
    for (const Result& res : r.faults.front().results) strategies.push_back(res.strategy);
  }
  std::size_t locked_width = 6;
  for (const FaultReport& f : r.faults) locked_width = std::max(locked_width, locked_label(f.faults).size());
  constexpr int kNumber = 14;
  constexpr int kStatus = 25;
  {
    std::ostringstream header;
    header << std::left << std::setw(static_cast<int>(locked_width) + 2) << "locked" << std::right
           << std::setw(kNumber) << "|dF0|";
    for (Strategy k : strategies) {
      header << "  " << std::setw(kNumber) << (std::string(to_string(k)) + " |dF|") << " " << std::left
             << std::setw(kStatus) << "status" << std::right;
    }
    std::string text = header.str();
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out << text << "\n";
  }
  for (const FaultReport& f : r.faults) {
    std::ostringstream line;
    const bool state_ok = r.status >= Status::Ok;
    line << std::left << std::setw(static_cast<int>(locked_width) + 2) << locked_label(f.faults) << std::right
         << std::setw(kNumber)
         << (state_ok && !f.results.empty() && f.results.front().status != Status::InvalidInput
                 ? fixed(f.results.front().jump_at_fault_norm)
                 : std::string("-"));
    for (const Result& res : f.results) {
      line << "  " << std::setw(kNumber) << (res.status < Status::Ok ? std::string("-") : fixed(res.final_jump_norm))
           << " " << std::left << std::setw(kStatus) << status_name(res.status) << std::right;
    }
    std::string text = line.str();
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out << text << "\n";
  }
  if (r.summary) {
    const FaultSummary& s = *r.summary;
    out << "\n" << s.fault_sets << " fault set" << (s.fault_sets == 1 ? "" : "s");
    if (s.has_worst_jump) {
      out << "; largest jump at the fault: " << fixed(s.worst_jump_at_fault) << " (" << locked_text(s.worst_jump_locked)
          << ")";
    }
    out << "\n";
    for (const StrategySummary& k : s.strategies) {
      out << "  " << std::left << std::setw(12) << to_string(k.strategy) << std::right << k.recoverable
          << " recoverable, " << k.degraded << " degraded, " << k.over_torque_limit << " over the torque limit, "
          << k.failed << " failed";
      if (k.has_worst) out << "; worst " << fixed(k.worst_final_jump) << " (" << locked_text(k.worst) << ")";
      out << "\n";
    }
  }
  return out.str();
}

std::vector<std::string> csv_columns(const Report& r) {
  std::vector<std::string> columns = {"fault", "strategy", "status", "rank", "final_jump_norm"};
  const char* component_fields[] = {"jump_at_fault", "manipulator_force", "human_force", "human_change",
                                    "final_jump",    "human_saturated",   "human_active"};
  for (const char* field : component_fields) {
    for (Component c : r.task.components) columns.push_back(std::string(field) + "_" + to_string(c));
  }
  const char* joint_fields[] = {"torque", "torque_change", "torque_violation", "torque_active"};
  for (const char* field : joint_fields) {
    for (int j : r.task.joints) columns.push_back(std::string(field) + "_j" + std::to_string(j + 1));
  }
  columns.push_back("iterations");
  columns.push_back("torque_bound");
  columns.push_back("condition_number");
  return columns;
}

std::string to_csv(const Report& r) {
  std::ostringstream out;
  csv_preamble(out, r);
  const std::vector<std::string> columns = csv_columns(r);
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  const int m = static_cast<int>(r.task.components.size());
  const int nt = static_cast<int>(r.task.joints.size());
  for (const FaultReport& f : r.faults) {
    std::string fault;
    for (int j : f.faults.joints()) {
      if (!fault.empty()) fault += ' ';
      fault += std::to_string(j + 1);
    }
    for (const Result& res : f.results) {
      const bool optimal = res.strategy == Strategy::Optimal;
      if (res.status < Status::Ok) {
        // No answer: the fault, the strategy and the status; every number empty.
        std::vector<std::string> row(columns.size());
        row[0] = fault;
        row[1] = to_string(res.strategy);
        row[2] = status_name(res.status);
        for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
        out << "\n";
        continue;
      }
      std::vector<std::string> row = {fault, to_string(res.strategy), status_name(res.status),
                                      std::to_string(res.rank_after), exact_number(res.final_jump_norm)};
      for (const TaskVector* v : {&res.jump_at_fault, &res.manipulator_force, &res.human_force, &res.human_change,
                                  &res.final_jump}) {
        for (int i = 0; i < m; ++i) row.push_back(exact_number((*v)[i]));
      }
      for (int i = 0; i < m; ++i) row.push_back(csv_bool(bit(res.human_saturated, i)));
      for (int i = 0; i < m; ++i) row.push_back(optimal ? csv_bool(bit(res.human_active, i)) : std::string{});
      for (int i = 0; i < nt; ++i) row.push_back(bit(res.locked, i) ? std::string{} : exact_number(res.torque[i]));
      for (int i = 0; i < nt; ++i) row.push_back(bit(res.locked, i) ? std::string{} : exact_number(res.torque_change[i]));
      for (int i = 0; i < nt; ++i) row.push_back(csv_bool(bit(res.torque_violation, i)));
      for (int i = 0; i < nt; ++i) row.push_back(optimal ? csv_bool(bit(res.torque_active, i)) : std::string{});
      row.push_back(optimal ? std::to_string(res.iterations) : std::string{});
      row.push_back(res.motor_torque_bounded ? "motor" : "task");
      row.push_back(csv_number_or_empty(f.condition_number));
      for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace ftforce::report
