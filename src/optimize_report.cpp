// optimize_report.cpp — the document of `ftforce optimize` (ftforce/optimize.hpp): JSON, a
// fixed-width table and CSV. Room: optimize (its output); the `faults` part is report.hpp's.
// q is written in the scenario's angle unit (prismatic joints in m); infinite values as null.
#include "ftforce/optimize.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace ftforce::optimize {
namespace {

using Json = nlohmann::ordered_json;

double factor(const Scenario& scenario) {
  return scenario.angle_unit == AngleUnit::Degree ? std::numbers::pi / 180.0 : 1.0;
}

std::vector<double> q_out(const JointVector& q, const Scenario& scenario) {
  std::vector<double> v(static_cast<std::size_t>(q.size()));
  for (int i = 0; i < q.size(); ++i) {
    const bool revolute = scenario.chain.joint(i).type == JointType::Revolute;
    v[static_cast<std::size_t>(i)] = revolute ? q[i] / factor(scenario) : q[i];
  }
  return v;
}

Json number(double value) { return std::isfinite(value) ? Json(value == 0.0 ? 0.0 : value) : Json(nullptr); }

Json sample_json(const Sample& s, const Outcome& o, const Scenario& scenario) {
  Json j;
  j["q"] = q_out(s.q, scenario);
  j["objective"] = number(s.measures.value(o.objective));
  j["worst_final_jump"] = number(s.measures.worst_final_jump);
  j["worst_jump_at_fault"] = number(s.measures.worst_jump_at_fault);
  j["mean_final_jump"] = number(s.measures.mean_final_jump);
  return j;
}

std::string q_text(const JointVector& q, const Scenario& scenario) {
  std::ostringstream text;
  text.precision(6);
  text << "[";
  const std::vector<double> v = q_out(q, scenario);
  for (std::size_t i = 0; i < v.size(); ++i) text << (i > 0 ? ", " : "") << (std::abs(v[i]) < 5e-7 ? 0.0 : v[i]);
  text << "]";
  return text.str();
}

std::string fixed(double value) {
  if (!std::isfinite(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(6);
  text << (std::abs(value) < 5e-7 ? 0.0 : value);
  return text.str();
}

std::string exact(double value) {
  if (!std::isfinite(value)) return std::string{};
  return report::exact_number(value);
}

std::string unit_name(const Scenario& scenario) { return scenario.angle_unit == AngleUnit::Degree ? "deg" : "rad"; }

}  // namespace

std::string to_json(const Outcome& o, const Scenario& scenario, int indent) {
  Json doc;
  doc["objective"] = to_string(o.objective);
  doc["strategy"] = to_string(o.strategy);
  doc["angle_unit"] = unit_name(scenario);
  doc["kept"] = o.mode == IkMode::Pose ? "pose" : "position";
  std::vector<int> held;
  for (int j : o.held.joints()) held.push_back(j + 1);
  doc["held_joints"] = held;
  doc["given"] = sample_json(o.given, o, scenario);
  Json chosen = sample_json(o.chosen, o, scenario);
  chosen["branch"] = o.chosen_branch + 1;
  doc["chosen"] = chosen;
  Json branches = Json::array();
  for (const Sample& s : o.branches) branches.push_back(sample_json(s, o, scenario));
  doc["branches"] = branches;
  doc["faults"] = Json::parse(report::to_json(o.faults));
  Json search;
  search["samples"] = o.sampled;
  search["refinements"] = o.refinements;
  search["objective_min"] = number(o.objective_min);
  search["objective_max"] = number(o.objective_max);
  search["redundancy"] = o.redundancy;
  search["parameter_joint"] = o.parameter_joint >= 0 ? Json(o.parameter_joint + 1) : Json(nullptr);
  Json points = Json::array();
  for (const Sample& s : o.samples) {
    Json p;
    p["q"] = q_out(s.q, scenario);
    p["objective"] = number(s.measures.value(o.objective));
    p["refined"] = s.refined;
    points.push_back(p);
  }
  search["points"] = points;
  doc["search"] = search;
  return doc.dump(indent, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string to_table(const Outcome& o, const Scenario& scenario) {
  std::ostringstream t;
  t << "objective: " << to_string(o.objective) << " (strategy " << to_string(o.strategy) << ", "
    << o.faults.faults.size() << " fault sets), keeping the TCP " << (o.mode == IkMode::Pose ? "pose" : "position")
    << "\n";
  t << "          objective        worst_final_jump worst_jump_at_fault q (" << unit_name(scenario) << ")\n";
  auto row = [&](const char* name, const Sample& s) {
    std::ostringstream line;
    line.width(8);
    line << std::left << name;
    for (double v : {s.measures.value(o.objective), s.measures.worst_final_jump, s.measures.worst_jump_at_fault}) {
      std::string text = fixed(v);
      line << "  " << std::string(text.size() < 17 ? 17 - text.size() : 0, ' ') << text;
    }
    line << "  " << q_text(s.q, scenario);
    t << line.str() << "\n";
  };
  row("given", o.given);
  row("chosen", o.chosen);
  t << "branch " << o.chosen_branch + 1 << " of " << o.branches.size();
  t << " (the distinct IK answers with the chosen";
  if (o.parameter_joint >= 0) t << " value of joint " << o.parameter_joint + 1;
  t << (o.parameter_joint >= 0 ? ")" : " pose)") << "\n";
  t << "search: " << o.sampled << " samples, " << o.refinements << " refinements, objective seen "
    << fixed(o.objective_min) << " .. " << fixed(o.objective_max);
  if (o.parameter_joint >= 0) t << " (self-motion by joint " << o.parameter_joint + 1 << ")";
  t << "\n\nfaults at the chosen q:\n" << report::to_ranking_table(o.faults);
  return t.str();
}

std::string to_csv(const Outcome& o, const Scenario& scenario) {
  std::ostringstream t;
  t << "configuration,branch,objective,worst_final_jump,worst_jump_at_fault,mean_final_jump";
  for (int i = 0; i < scenario.chain.dof(); ++i) t << ",q" << i + 1;
  t << "\n";
  auto row = [&](const std::string& name, const std::string& branch, const Sample& s) {
    t << name << "," << branch << "," << exact(s.measures.value(o.objective)) << "," << exact(s.measures.worst_final_jump)
      << "," << exact(s.measures.worst_jump_at_fault) << "," << exact(s.measures.mean_final_jump);
    for (double v : q_out(s.q, scenario)) t << "," << report::exact_number(v);
    t << "\n";
  };
  row("given", "", o.given);
  row("chosen", std::to_string(o.chosen_branch + 1), o.chosen);
  for (std::size_t b = 0; b < o.branches.size(); ++b) row("branch", std::to_string(b + 1), o.branches[b]);
  return t.str();
}

}  // namespace ftforce::optimize
