// simulation_report.cpp — a simulation's Outcome as CSV and JSON (nlohmann, private), and
// the names of the simulation's settings. Formats only: never simulates. Built with or
// without MuJoCo, so `ftforce simulate` fails with a clear message in a build without it.
// Room: report layer of the simulation. May touch simulation.hpp's plain types.
#include "ftforce/simulation.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace ftforce::sim {
namespace {

using Json = nlohmann::ordered_json;

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v == 0.0 ? 0.0 : v);
  return buffer;
}

Json vector_json(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Json number_json(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::vector<std::string> columns(const Outcome& o) {
  std::vector<std::string> c{"t"};
  for (const std::string& name : o.components) c.push_back("f_" + name);
  for (const std::string& name : o.components) c.push_back("h_" + name);
  const std::size_t n = o.joints.size();
  for (std::size_t j = 1; j <= n; ++j) c.push_back("tau_" + std::to_string(j));
  for (std::size_t j = 1; j <= n; ++j) c.push_back("q_" + std::to_string(j));
  for (std::size_t j = 1; j <= n; ++j) c.push_back("lock_" + std::to_string(j));
  return c;
}

void row(const Sample& x, std::vector<double>& out) {
  out.clear();
  out.push_back(x.t);
  for (int i = 0; i < x.force.size(); ++i) out.push_back(x.force[i]);
  for (int i = 0; i < x.human.size(); ++i) out.push_back(x.human[i]);
  for (int i = 0; i < x.torque.size(); ++i) out.push_back(x.torque[i]);
  for (int i = 0; i < x.q.size(); ++i) out.push_back(x.q[i]);
  for (int i = 0; i < x.lock_torque.size(); ++i) out.push_back(x.lock_torque[i]);
}

Json limit_json(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(number_json(v[i]));
  return a;
}

Json summary_object(const Outcome& o) {
  const Summary& s = o.summary;
  const Settings& set = o.settings;
  Json j;
  j["components"] = o.components;
  j["fault_joints"] = Json::array();
  for (int k : set.fault.joints.joints()) j["fault_joints"].push_back(k + 1);
  j["kind"] = to_string(set.fault.kind);
  j["hold"] = to_string(set.hold.type);
  j["strategy"] = ftforce::to_string(set.strategy);
  j["gravity"] = set.gravity;
  j["fault_at"] = set.fault.at;
  j["detection_delay"] = set.detection_delay;
  j["force_before"] = vector_json(s.force_before);
  j["jump_at_fault"] = vector_json(s.jump_at_fault);
  j["static_jump_at_fault"] = vector_json(s.static_jump_at_fault);
  j["paper_jump_at_fault"] = vector_json(s.paper_jump_at_fault);
  j["final_jump"] = vector_json(s.final_jump);
  j["static_final_jump"] = vector_json(s.static_final_jump);
  j["predicted_final_jump"] = vector_json(s.predicted_final_jump);
  // Norms by unit: N over the force components, N m over the moment components.
  j["peak_force_jump"] = s.peak_force_jump;
  j["final_force_jump_norm"] = s.final_force_jump_norm;
  if (s.has_moments) {
    j["peak_moment_jump"] = s.peak_moment_jump;
    j["final_moment_jump_norm"] = s.final_moment_jump_norm;
  }
  if (!std::isnan(s.peak_weighted_jump)) j["peak_weighted_jump"] = s.peak_weighted_jump;
  j["settling_time"] = number_json(s.settling_time);
  j["settling_band"] = s.band;
  if (s.has_moments) j["settling_band_moment"] = s.band_moment;
  j["human_peak"] = vector_json(s.human_peak);
  j["human_min"] = limit_json(s.human_min);
  j["human_max"] = limit_json(s.human_max);
  j["brake_peak"] = s.brake_peak;
  j["redundant"] = s.redundant;
  j["null_space"] = s.null_space;
  j["solver_status"] = ftforce::to_string(s.solver_status);
  j["events"] = Json::array();
  for (const Event& e : s.events) {
    Json event;
    event["time"] = e.time;
    event["kind"] = to_string(e.kind);
    event["detail"] = e.detail;
    j["events"].push_back(std::move(event));
  }
  j["warnings"] = o.warnings;
  return j;
}

// A CSV cell: quoted when it holds a comma, a quote or a line break.
std::string cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

const char* to_string(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::TaskTorqueLoss: return "task_torque_loss";
    case FaultKind::TorqueLoss: return "torque_loss";
    case FaultKind::Brake: return "brake";
  }
  return "?";
}

const char* to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::ContactLost: return "contact_lost";
    case EventKind::HumanAtLimit: return "human_at_limit";
    case EventKind::JointAtLimit: return "joint_at_limit";
    case EventKind::TorqueAtLimit: return "torque_at_limit";
    case EventKind::ToolMoved: return "tool_moved";
  }
  return "?";
}

const char* to_string(HoldType type) noexcept {
  switch (type) {
    case HoldType::Point: return "point";
    case HoldType::Weld: return "weld";
    case HoldType::Wall: return "wall";
  }
  return "?";
}

std::string to_csv(const Outcome& o) {
  std::string text;
  const std::vector<std::string> c = columns(o);
  for (std::size_t i = 0; i < c.size(); ++i) text += (i ? "," : "") + c[i];
  text += "\n";
  std::vector<double> values;
  for (const Sample& x : o.samples) {
    row(x, values);
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) text += ",";
      text += number(values[i]);
    }
    text += "\n";
  }
  return text;
}

std::string to_json(const Outcome& o) {
  Json j;
  j["summary"] = summary_object(o);
  const std::vector<std::string> c = columns(o);
  std::vector<Json> series(c.size(), Json::array());
  std::vector<double> values;
  for (const Sample& x : o.samples) {
    row(x, values);
    for (std::size_t i = 0; i < values.size(); ++i) series[i].push_back(values[i]);
  }
  Json s = Json::object();
  for (std::size_t i = 0; i < c.size(); ++i) s[c[i]] = std::move(series[i]);
  j["series"] = std::move(s);
  return j.dump(1) + "\n";
}

std::string summary_json(const Outcome& o) { return summary_object(o).dump(2) + "\n"; }

std::string summary_csv(const Outcome& o) {
  // One row per task component: the vectors side by side; the norms, peaks and bands of the
  // row's unit (N for forces, N m for moments) and the scalars repeat. The events and the
  // weighted peak follow as comment lines.
  const Summary& s = o.summary;
  std::string text =
      "component,unit,force_before,jump_at_fault,static_jump_at_fault,paper_jump_at_fault,final_jump,"
      "static_final_jump,predicted_final_jump,peak_jump,final_jump_norm,settling_band,settling_time,human_peak,"
      "human_min,human_max\n";
  for (std::size_t i = 0; i < o.components.size(); ++i) {
    const int k = static_cast<int>(i);
    const bool moment = !o.components[i].empty() && o.components[i][0] == 'm';
    text += o.components[i] + "," + (moment ? "N m" : "N") + "," + number(s.force_before[k]) + "," +
            number(s.jump_at_fault[k]) + "," + number(s.static_jump_at_fault[k]) + "," +
            number(s.paper_jump_at_fault[k]) + "," + number(s.final_jump[k]) + "," + number(s.static_final_jump[k]) +
            "," + number(s.predicted_final_jump[k]) + "," + number(moment ? s.peak_moment_jump : s.peak_force_jump) +
            "," + number(moment ? s.final_moment_jump_norm : s.final_force_jump_norm) + "," +
            number(moment ? s.band_moment : s.band) + "," + number(s.settling_time) + "," + number(s.human_peak[k]) +
            "," + number(s.human_min[k]) + "," + number(s.human_max[k]) + "\n";
  }
  if (!std::isnan(s.peak_weighted_jump)) text += "# peak_weighted_jump," + number(s.peak_weighted_jump) + "\n";
  for (const Event& e : s.events) {
    text += "# event," + number(e.time) + "," + to_string(e.kind) + "," + cell(e.detail) + "\n";
  }
  return text;
}

}  // namespace ftforce::sim
