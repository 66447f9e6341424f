// report_tables.cpp — `solve`'s and `faults`' documents as tables a paper can take: Markdown
// pipe tables and LaTeX tabulars in booktabs style (see report.hpp; the layouts are in
// docs/scenario-format.md). Room: report layer (figures). Reads only the JSON document
// (report::to_json's), so that the CLI's `--format markdown|latex` and Python's
// ftforce.to_markdown/to_latex of a document share this one implementation. Joints are
// 1-based, units are in every header, numbers have 4 decimals as in `--format table`.
#include "ftforce/report.hpp"

#include "text.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce::report {
namespace {

using Json = nlohmann::ordered_json;

// ---- reading the document, each problem named by its key -------------------------------------

[[noreturn]] void bad(const std::string& where, const std::string& problem) {
  throw std::invalid_argument("document" + where + ": " + problem);
}

const Json& member(const Json& object, const std::string& key, const std::string& where) {
  if (!object.is_object()) bad(where, "expected an object");
  const auto it = object.find(key);
  if (it == object.end()) bad(where, "no key '" + key + "' (not a document of ftforce solve or faults --format json)");
  return *it;
}

std::string text_of(const Json& value, const std::string& where) {
  if (!value.is_string()) bad(where, "expected a string");
  return value.get<std::string>();
}

std::string text_at(const Json& object, const std::string& key, const std::string& where) {
  return text_of(member(object, key, where), where + "." + key);
}

// A number; null is NaN (no bound, a locked joint, no answer: the caller knows which).
double number_of(const Json& value, const std::string& where) {
  if (value.is_null()) return std::nan("");
  if (!value.is_number()) bad(where, "expected a number or null");
  return value.get<double>();
}

// Strategy, status and frame names are identifiers (robot_first, over_torque_limit, tool): the
// table's body then holds ASCII only, which LaTeX takes without any package.
std::string identifier_of(const Json& value, const std::string& where) {
  const std::string text = text_of(value, where);
  bool ok = !text.empty() && text.size() <= 40;
  for (const char c : text) ok = ok && ((c >= 'a' && c <= 'z') || c == '_');
  if (!ok) bad(where, detail::in_quotes(text) + " is not a name of lower-case letters and '_'");
  return text;
}

std::vector<double> numbers_at(const Json& object, const std::string& key, std::size_t size, const std::string& where) {
  const Json& value = member(object, key, where);
  const std::string here = where + "." + key;
  std::vector<double> out;
  if (value.is_null()) return std::vector<double>(size, std::nan(""));
  if (!value.is_array() || value.size() != size) {
    bad(here, "expected an array of " + std::to_string(size) + " numbers");
  }
  for (std::size_t i = 0; i < value.size(); ++i) out.push_back(number_of(value[i], here + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<bool> flags_at(const Json& object, const std::string& key, std::size_t size, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) return std::vector<bool>(size, false);  // not every answer has every flag
  const std::string here = where + "." + key;
  if (!it->is_array() || it->size() != size) bad(here, "expected an array of " + std::to_string(size) + " flags");
  std::vector<bool> out;
  for (std::size_t i = 0; i < size; ++i) {
    if (!(*it)[i].is_boolean()) bad(here + "[" + std::to_string(i) + "]", "expected true or false");
    out.push_back((*it)[i].get<bool>());
  }
  return out;
}

std::vector<int> joints_of(const Json& value, const std::string& where) {
  if (!value.is_array() || value.empty()) bad(where, "expected a non-empty array of joint numbers");
  std::vector<int> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const Json& j = value[i];
    if (!j.is_number_integer() || j.get<long long>() < 1 || j.get<long long>() > 1000) {
      bad(where + "[" + std::to_string(i) + "]", "expected a joint number >= 1");
    }
    out.push_back(j.get<int>());
  }
  return out;
}

// ---- what a document says --------------------------------------------------------------------

struct Answer {
  std::string strategy;
  std::string status;
  std::string message;
  bool answered = false;
  double final_jump_norm = std::nan("");
  std::vector<double> final_jump, manipulator_force, human_force, human_change, torque, torque_change;
  std::vector<bool> torque_violation;
};

struct Fault {
  std::vector<int> locked;
  bool answered = false;  // jump_at_fault known
  std::vector<double> jump_at_fault;
  double jump_at_fault_norm = std::nan("");
  std::vector<Answer> answers;
};

struct StrategyCounts {
  std::string strategy;
  long long recoverable = 0, degraded = 0, failed = 0, over_torque_limit = -1;  // -1: not in the document
  bool has_worst = false;
  std::vector<int> worst;
  double worst_final_jump = std::nan("");
};

struct Document {
  std::string robot, source, frame, status, message, torque_bound;
  std::vector<std::string> components, joint_types, warnings;
  std::vector<int> joints;
  std::vector<double> weights, task_force, manipulator_force, human_force, human_min, human_max, residual, torque,
      gravity_torque, torque_min, torque_max;
  bool motor_bounded = false;
  std::vector<Fault> faults;
  bool has_summary = false;
  long long fault_sets = 0;
  bool has_worst_jump = false;
  std::vector<int> worst_jump_locked;
  double worst_jump_at_fault = std::nan("");
  std::vector<StrategyCounts> counts;
};

bool is_force(const std::string& component) { return !component.empty() && component[0] == 'f'; }

Answer read_answer(const std::string& strategy, const Json& value, std::size_t m, std::size_t nt,
                   const std::string& where) {
  Answer a;
  a.strategy = strategy;
  a.status = identifier_of(member(value, "status", where), where + ".status");
  const auto message = value.find("message");
  if (message != value.end() && message->is_string()) a.message = message->get<std::string>();
  a.answered = value.find("final_jump_norm") != value.end();
  if (!a.answered) return a;
  a.final_jump_norm = number_of(value["final_jump_norm"], where + ".final_jump_norm");
  a.final_jump = numbers_at(value, "final_jump", m, where);
  a.manipulator_force = numbers_at(value, "manipulator_force", m, where);
  a.human_force = numbers_at(value, "human_force", m, where);
  a.human_change = numbers_at(value, "human_change", m, where);
  a.torque = numbers_at(value, "torque", nt, where);
  a.torque_change = numbers_at(value, "torque_change", nt, where);
  a.torque_violation = flags_at(value, "torque_violation", nt, where);
  return a;
}

Document read(const Json& doc) {
  Document d;
  if (!doc.is_object()) bad("", "expected an object (the document of ftforce solve or faults --format json)");
  d.robot = text_at(doc, "robot", "");
  if (doc.contains("source")) d.source = text_at(doc, "source", "");
  d.frame = identifier_of(member(doc, "frame", ""), ".frame");
  const Json& components = member(doc, "components", "");
  if (!components.is_array() || components.empty()) bad(".components", "expected a non-empty array of names");
  for (std::size_t i = 0; i < components.size(); ++i) {
    const std::string c = text_of(components[i], ".components[" + std::to_string(i) + "]");
    if (c.size() != 2 || (c[0] != 'f' && c[0] != 'm') || c[1] < 'x' || c[1] > 'z') {
      bad(".components[" + std::to_string(i) + "]", detail::in_quotes(c) + " is not one of fx, fy, fz, mx, my, mz");
    }
    d.components.push_back(c);
  }
  d.joints = joints_of(member(doc, "joints", ""), ".joints");
  const Json& types = member(doc, "joint_types", "");
  if (!types.is_array() || types.size() != d.joints.size()) {
    bad(".joint_types", "expected an array of " + std::to_string(d.joints.size()) + " joint types");
  }
  for (std::size_t i = 0; i < types.size(); ++i) {
    const std::string t = text_of(types[i], ".joint_types[" + std::to_string(i) + "]");
    if (t != "revolute" && t != "prismatic") {
      bad(".joint_types[" + std::to_string(i) + "]", detail::in_quotes(t) + " is not one of revolute, prismatic");
    }
    d.joint_types.push_back(t);
  }
  const std::size_t m = d.components.size(), nt = d.joints.size();
  d.weights = numbers_at(doc, "weights", m, "");
  d.status = identifier_of(member(doc, "status", ""), ".status");
  if (doc.contains("message")) d.message = text_at(doc, "message", "");
  d.task_force = numbers_at(doc, "task_force", m, "");
  d.manipulator_force = numbers_at(doc, "manipulator_force", m, "");
  d.human_force = numbers_at(doc, "human_force", m, "");
  const Json& limit = member(doc, "human_limit", "");
  d.human_min = numbers_at(limit, "min", m, ".human_limit");
  d.human_max = numbers_at(limit, "max", m, ".human_limit");
  // Empty when the state before the fault has no answer.
  if (doc.contains("task_force_residual") && !(doc["task_force_residual"].is_array() && doc["task_force_residual"].empty())) {
    d.residual = numbers_at(doc, "task_force_residual", m, "");
  }
  d.torque = numbers_at(doc, "torque", nt, "");
  d.torque_bound = text_at(doc, "torque_bound", "");
  d.motor_bounded = d.torque_bound == "motor";
  d.gravity_torque = numbers_at(doc, "gravity_torque", nt, "");
  const Json& torque_limit = member(doc, "torque_limit", "");
  d.torque_min = numbers_at(torque_limit, "min", nt, ".torque_limit");
  d.torque_max = numbers_at(torque_limit, "max", nt, ".torque_limit");
  if (doc.contains("warnings")) {
    const Json& warnings = doc["warnings"];
    if (!warnings.is_array()) bad(".warnings", "expected an array of strings");
    for (std::size_t i = 0; i < warnings.size(); ++i) {
      d.warnings.push_back(text_of(warnings[i], ".warnings[" + std::to_string(i) + "]"));
    }
  }
  const Json& faults = member(doc, "faults", "");
  if (!faults.is_array()) bad(".faults", "expected an array");
  for (std::size_t k = 0; k < faults.size(); ++k) {
    const std::string where = ".faults[" + std::to_string(k) + "]";
    const Json& f = faults[k];
    Fault fault;
    fault.locked = joints_of(member(f, "locked", where), where + ".locked");
    if (f.contains("jump_at_fault") && !f["jump_at_fault"].is_null()) {
      fault.answered = true;
      fault.jump_at_fault = numbers_at(f, "jump_at_fault", m, where);
      fault.jump_at_fault_norm = number_of(member(f, "jump_at_fault_norm", where), where + ".jump_at_fault_norm");
    }
    const Json& strategies = member(f, "strategies", where);
    if (!strategies.is_object()) bad(where + ".strategies", "expected an object");
    for (const auto& [name, value] : strategies.items()) {
      identifier_of(Json(name), where + ".strategies");
      fault.answers.push_back(read_answer(name, value, m, nt, where + ".strategies." + name));
    }
    d.faults.push_back(std::move(fault));
  }
  const auto summary = doc.find("summary");
  if (summary != doc.end() && !summary->is_null()) {
    d.has_summary = true;
    const Json& fault_sets = member(*summary, "fault_sets", ".summary");
    if (!fault_sets.is_number_integer()) bad(".summary.fault_sets", "expected a whole number");
    d.fault_sets = fault_sets.get<long long>();
    const Json& worst = member(*summary, "worst_jump_at_fault", ".summary");
    if (!worst.is_null()) {
      d.has_worst_jump = true;
      d.worst_jump_locked = joints_of(member(worst, "locked", ".summary.worst_jump_at_fault"),
                                      ".summary.worst_jump_at_fault.locked");
      d.worst_jump_at_fault = number_of(member(worst, "norm", ".summary.worst_jump_at_fault"),
                                        ".summary.worst_jump_at_fault.norm");
    }
    const Json& strategies = member(*summary, "strategies", ".summary");
    if (!strategies.is_object()) bad(".summary.strategies", "expected an object");
    for (const auto& item : strategies.items()) {
      // Named references, not a structured binding: C++17 lets no lambda capture one (clang).
      const std::string& name = item.key();
      const Json& value = item.value();
      StrategyCounts c;
      c.strategy = identifier_of(Json(name), ".summary.strategies");
      const std::string where = ".summary.strategies." + name;
      auto count = [&](const char* key) {
        const Json& v = member(value, key, where);
        if (!v.is_number_integer()) bad(where + "." + key, "expected a whole number");
        return v.get<long long>();
      };
      c.recoverable = count("recoverable");
      c.degraded = count("degraded");
      c.failed = count("failed");
      if (value.contains("over_torque_limit")) c.over_torque_limit = count("over_torque_limit");
      const Json& w = member(value, "worst", where);
      if (!w.is_null()) {
        c.has_worst = true;
        c.worst = joints_of(member(w, "locked", where + ".worst"), where + ".worst.locked");
        c.worst_final_jump = number_of(member(w, "final_jump_norm", where + ".worst"), where + ".worst.final_jump_norm");
      }
      d.counts.push_back(std::move(c));
    }
  }
  return d;
}

// ---- a table, written as Markdown or LaTeX ---------------------------------------------------

// Markdown: the characters that could start inline markup or end a table cell are escaped
// with a backslash (CommonMark and GitHub's tables); control characters are shown escaped.
std::string md_escape(const std::string& text) {
  std::string out;
  for (const char c : detail::printable(text)) {
    if (std::string("\\`*_[]<>|~&$").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

// LaTeX text mode: the ten special characters (the body holds only ASCII by construction).
std::string tex_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '\\': out += "\\textbackslash{}"; break;
      case '{': out += "\\{"; break;
      case '}': out += "\\}"; break;
      case '$': out += "\\$"; break;
      case '&': out += "\\&"; break;
      case '#': out += "\\#"; break;
      case '%': out += "\\%"; break;
      case '_': out += "\\_"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      default: out += c;
    }
  }
  return out;
}

// A LaTeX comment line: the text is skipped by TeX up to the line's end, so only line breaks
// (escaped by printable) matter; any bytes may stand there.
std::string tex_comment(const std::string& text) { return "% " + detail::printable(text) + "\n"; }

struct Cell {
  std::string md, tex;
  bool bold = false;
};

Cell word(const std::string& text) { return {md_escape(text), tex_escape(text)}; }
Cell both(const std::string& md, const std::string& tex) { return {md, tex}; }
Cell dash() { return {"-", "--"}; }  // does not apply

// 4 decimals as `--format table`; a value that rounds to zero prints without a sign.
std::string fixed(double value) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << value;
  std::string text = out.str();
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

// A number; `absent` for NaN or an infinite value (no bound, no answer), `bold` to flag it.
Cell number(double value, const std::string& absent = "none", bool bold = false) {
  if (!std::isfinite(value)) return word(absent);
  const std::string text = fixed(value);
  Cell c{bold ? "**" + text + "**" : text, bold ? "$\\mathbf{" + text + "}$" : "$" + text + "$"};
  c.bold = bold;
  return c;
}

struct Column {
  std::string group;       // a heading over several columns (LaTeX \multicolumn), or empty
  std::string md, tex;     // the column's heading, its unit in parentheses
  bool numeric = true;     // right-aligned
};

struct Table {
  std::vector<Column> columns;
  std::vector<std::vector<Cell>> rows;
  std::vector<std::size_t> breaks;  // a rule before these rows (LaTeX); Markdown has none
  void add(std::vector<Cell> row) {
    row.resize(columns.size());
    rows.push_back(std::move(row));
  }
  void rule() { breaks.push_back(rows.size()); }
};

std::string markdown(const Table& t) {
  std::ostringstream out;
  out << "|";
  for (const Column& c : t.columns) out << " " << (c.group.empty() ? c.md : md_escape(c.group) + " " + c.md) << " |";
  out << "\n|";
  for (const Column& c : t.columns) out << (c.numeric ? " ---: |" : " :--- |");
  out << "\n";
  for (const std::vector<Cell>& row : t.rows) {
    out << "|";
    for (const Cell& cell : row) out << " " << cell.md << " |";
    out << "\n";
  }
  return out.str();
}

std::string latex(const Table& t) {
  std::ostringstream out;
  out << "\\begin{tabular}{";
  for (const Column& c : t.columns) out << (c.numeric ? 'r' : 'l');
  out << "}\n\\toprule\n";
  bool groups = false;
  for (const Column& c : t.columns) groups = groups || !c.group.empty();
  if (groups) {
    for (std::size_t i = 0; i < t.columns.size();) {
      std::size_t span = 1;
      while (i + span < t.columns.size() && t.columns[i + span].group == t.columns[i].group) ++span;
      out << (i ? " & " : "");
      if (t.columns[i].group.empty()) {
        for (std::size_t k = 1; k < span; ++k) out << " & ";
      } else {
        out << "\\multicolumn{" << span << "}{c}{" << tex_escape(t.columns[i].group) << "}";
      }
      i += span;
    }
    out << " \\\\\n";
  }
  for (std::size_t i = 0; i < t.columns.size(); ++i) out << (i ? " & " : "") << t.columns[i].tex;
  out << " \\\\\n\\midrule\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    for (const std::size_t b : t.breaks) {
      if (b == r && r > 0) out << "\\midrule\n";
    }
    for (std::size_t i = 0; i < t.rows[r].size(); ++i) out << (i ? " & " : "") << t.rows[r][i].tex;
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n";
  return out.str();
}

// ---- the words and symbols ---------------------------------------------------------------------

// `items` joined by `separator` (appended piece by piece: GCC 12 warns, -Wrestrict, a false
// positive, on "literal" + std::string in a loop).
template <class Items, class Text>
std::string joined(const Items& items, const char* separator, Text text) {
  std::string out;
  bool first = true;
  for (const auto& item : items) {
    if (!first) out += separator;
    out += text(item);
    first = false;
  }
  return out;
}

std::string words(std::string identifier) {  // robot_first -> robot first
  for (char& c : identifier) c = c == '_' ? ' ' : c;
  return identifier;
}

const char* component_unit(const std::string& c) { return is_force(c) ? "N" : "N m"; }
std::string tex_unit(const std::string& unit) { return unit == "N m" ? "N\\,m" : unit; }

Column component_column(const std::string& c) {
  const std::string unit = component_unit(c);
  const std::string symbol = std::string(is_force(c) ? "F" : "M") + "_" + c[1];
  return {"", c + " (" + unit + ")", "$" + symbol + "$ (" + tex_unit(unit) + ")"};
}

Column joint_column(int joint, const std::string& type) {
  const std::string unit = type == "revolute" ? "N m" : "N";
  return {"", "joint " + std::to_string(joint) + " (" + unit + ")",
          "joint " + std::to_string(joint) + " (" + tex_unit(unit) + ")"};
}

bool weighted(const Document& d) {
  for (double w : d.weights) {
    if (w != 1.0) return true;
  }
  return false;
}

std::string short_number(double value) {
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

std::string weights_text(const Document& d) {
  return "W = diag(" + joined(d.weights, ", ", short_number) + ")";
}

// The unit of a jump norm ||W dF|| (as --format table says it): N or N m, or a weighted norm.
std::string norm_unit(const Document& d) {
  if (weighted(d)) return "weighted";
  bool force = false, moment = false;
  for (const std::string& c : d.components) (is_force(c) ? force : moment) = true;
  if (force && moment) return "N and N m added";
  return force ? "N" : "N m";
}

std::string norm_heading(const Document& d) {
  const std::string unit = norm_unit(d);
  return unit == "weighted" ? "weighted norm" : "norm (" + unit + ")";
}

std::string tex_norm_unit(const Document& d) {
  const std::string unit = norm_unit(d);
  if (unit == "weighted") return "weighted";
  if (unit == "N and N m added") return "N and N\\,m added";
  return tex_unit(unit);
}

std::string locked_words(const std::vector<int>& locked) {
  std::string text = locked.size() == 1 ? "joint " : "joints ";
  text += joined(locked, ", ", [](int j) { return std::to_string(j); });
  return text + " locked";
}

std::string locked_label(const std::vector<int>& locked) {
  return joined(locked, "+", [](int j) { return std::to_string(j); });
}

// What the document is, in one line each (Markdown's text before the tables, LaTeX comments).
std::vector<std::string> preamble(const Document& d) {
  const std::string joints = joined(d.joints, ", ", [](int j) { return std::to_string(j); });
  const std::string components = joined(d.components, ", ", [](const std::string& c) { return c; });
  std::vector<std::string> lines;
  lines.push_back(std::string("ftforce ") + (d.has_summary ? "faults" : "solve") + ": robot " + d.robot +
                  (d.source.empty() ? "" : ", scenario " + d.source));
  std::string norms = "norms ||dF|| in " + norm_unit(d);
  if (weighted(d)) norms = "norms ||W dF||, " + weights_text(d);
  lines.push_back("task " + components + " in the " + d.frame + " frame by joints " + joints +
                  "; dF = F~ - F (after minus before); " + norms +
                  (d.has_summary ? "; fault sets worst first" : ""));
  return lines;
}

std::vector<std::string> notes(const Document& d, bool bold_used) {
  std::vector<std::string> out;
  if (bold_used) {
    out.push_back(std::string("bold: a torque beyond the joint's limit (the limits bound ") +
                  (d.motor_bounded ? "the motor torque G + tau + U" : "tau + U") + ")");
  }
  if (d.status != "ok" && !d.message.empty()) out.push_back("no answer before the fault: " + d.message);
  for (const Fault& f : d.faults) {
    for (const Answer& a : f.answers) {
      if (!a.answered && !a.message.empty()) out.push_back("no answer: " + a.message);
    }
  }
  for (const std::string& w : d.warnings) out.push_back("warning: " + w);
  return out;
}

// ---- solve: the forces per component, the torques per joint -----------------------------------

std::string answer_case(const Fault& f, const Answer& a) {
  return locked_words(f.locked) + ", " + words(a.strategy) + ": " + words(a.status);
}

Table forces_table(const Document& d) {
  Table t;
  t.columns.push_back({"", "case", "case", false});
  t.columns.push_back({"", "quantity", "quantity", false});
  for (const std::string& c : d.components) t.columns.push_back(component_column(c));
  t.columns.push_back({"", norm_heading(d), norm_unit(d) == "weighted" ? "weighted norm" : "norm (" + tex_norm_unit(d) + ")"});
  auto row = [&](const Cell& first, const Cell& quantity, const std::vector<double>& v, double norm = std::nan(""),
                 const std::string& absent = "none") {
    std::vector<Cell> cells = {first, quantity};
    for (double x : v) cells.push_back(number(x, absent));
    cells.push_back(std::isnan(norm) ? Cell{} : number(norm));
    t.add(std::move(cells));
  };
  const bool answered = d.status == "ok";
  if (answered) {
    row(word("before the fault"), both("task force F", "task force $F$"), d.task_force);
    row({}, both("manipulator force P tau", "manipulator force $P\\tau$"), d.manipulator_force);
    // The residual only where the arm cannot make the given force (report's own threshold).
    double lost = 0.0, given = 0.0;
    for (std::size_t i = 0; i < d.residual.size(); ++i) {
      lost += d.residual[i] * d.residual[i];
      const double g = d.residual[i] + d.manipulator_force[i];
      given += g * g;
    }
    if (std::sqrt(lost) > kResidualTolerance * std::sqrt(given)) row({}, both("residual (not made)", "residual (not made)"), d.residual);
    row({}, both("human force hF", "human force $h_F$"), d.human_force);
  } else {
    t.add({word("before the fault"), word("no answer: " + words(d.status))});
  }
  row(answered ? Cell{} : word("before the fault"), both("human limit min", "human limit min"), d.human_min);
  row({}, both("human limit max", "human limit max"), d.human_max);
  for (const Fault& f : d.faults) {
    t.rule();
    if (f.answered) {
      row(word(locked_words(f.locked)), both("jump at the fault dF0", "jump at the fault $\\Delta F_0$"), f.jump_at_fault,
          f.jump_at_fault_norm);
    } else {
      t.add({word(locked_words(f.locked)), word("no answer")});
    }
    for (const Answer& a : f.answers) {
      if (!a.answered) {
        t.add({word(answer_case(f, a)), word("no answer")});
        continue;
      }
      row(word(answer_case(f, a)), both("manipulator force Pk (tau + U)", "manipulator force $P_k(\\tau + U)$"),
          a.manipulator_force);
      row({}, both("human force hF + dh", "human force $h_F + \\Delta h$"), a.human_force);
      row({}, both("final jump dF", "final jump $\\Delta F$"), a.final_jump, a.final_jump_norm);
    }
  }
  return t;
}

Table torques_table(const Document& d, bool& bold_used) {
  Table t;
  t.columns.push_back({"", "case", "case", false});
  t.columns.push_back({"", "quantity", "quantity", false});
  for (std::size_t i = 0; i < d.joints.size(); ++i) t.columns.push_back(joint_column(d.joints[i], d.joint_types[i]));
  auto row = [&](const Cell& first, const Cell& quantity, const std::vector<double>& v, const std::string& absent,
                 const std::vector<bool>& flagged = {}) {
    std::vector<Cell> cells = {first, quantity};
    for (std::size_t i = 0; i < v.size(); ++i) {
      const bool bold = i < flagged.size() && flagged[i];
      bold_used = bold_used || bold;
      cells.push_back(number(v[i], absent, bold));
    }
    t.add(std::move(cells));
  };
  std::vector<double> motor(d.torque.size());
  for (std::size_t i = 0; i < motor.size(); ++i) motor[i] = d.gravity_torque[i] + d.torque[i];
  const bool answered = d.status == "ok";
  if (answered) {
    row(word("before the fault"), both("torque tau", "torque $\\tau$"), d.torque, "none");
    if (d.motor_bounded) {
      row({}, both("gravity torque G", "gravity torque $G$"), d.gravity_torque, "none");
      row({}, both("motor torque G + tau", "motor torque $G + \\tau$"), motor, "none");
    }
  } else {
    t.add({word("before the fault"), word("no answer: " + words(d.status))});
  }
  row(answered ? Cell{} : word("before the fault"), both("torque limit min", "torque limit min"), d.torque_min, "none");
  row({}, both("torque limit max", "torque limit max"), d.torque_max, "none");
  for (const Fault& f : d.faults) {
    t.rule();
    for (const Answer& a : f.answers) {
      if (!a.answered) {
        t.add({word(answer_case(f, a)), word("no answer")});
        continue;
      }
      row(word(answer_case(f, a)), both("torque change U", "torque change $U$"), a.torque_change, "locked");
      if (d.motor_bounded) {
        std::vector<double> after(a.torque.size());
        for (std::size_t i = 0; i < after.size(); ++i) after[i] = d.gravity_torque[i] + a.torque[i];
        row({}, both("motor torque G + tau + U", "motor torque $G + \\tau + U$"), after, "locked", a.torque_violation);
      } else {
        row({}, both("torque tau + U", "torque $\\tau + U$"), a.torque, "locked", a.torque_violation);
      }
    }
  }
  return t;
}

// ---- faults: the ranking and the summary -------------------------------------------------------

Table ranking_table(const Document& d) {
  Table t;
  const std::string unit = norm_unit(d);
  const bool w = unit == "weighted";
  const std::string md_norm = w ? "(weighted)" : "(" + unit + ")";
  const std::string tex_norm = w ? "(weighted)" : "(" + tex_norm_unit(d) + ")";
  t.columns.push_back({"", "locked", "locked", false});
  t.columns.push_back({"", "\\|dF0\\| " + md_norm, "$\\|\\Delta F_0\\|$ " + tex_norm});
  std::vector<std::string> strategies;
  if (!d.faults.empty()) {
    for (const Answer& a : d.faults.front().answers) strategies.push_back(a.strategy);
  }
  for (const std::string& s : strategies) {
    t.columns.push_back({words(s), "\\|dF\\| " + md_norm, "$\\|\\Delta F\\|$ " + tex_norm});
    t.columns.push_back({words(s), "status", "status", false});
  }
  for (const Fault& f : d.faults) {
    std::vector<Cell> cells = {word(locked_label(f.locked)), number(f.jump_at_fault_norm, "no answer")};
    for (const std::string& s : strategies) {
      const Answer* found = nullptr;
      for (const Answer& a : f.answers) found = a.strategy == s ? &a : found;
      if (found == nullptr) {
        cells.push_back(dash());
        cells.push_back(dash());
      } else {
        cells.push_back(found->answered ? number(found->final_jump_norm) : dash());
        cells.push_back(word(words(found->status)));
      }
    }
    t.add(std::move(cells));
  }
  return t;
}

Table summary_table(const Document& d) {
  Table t;
  bool over = false;
  for (const StrategyCounts& c : d.counts) over = over || c.over_torque_limit >= 0;
  const std::string unit = norm_unit(d);
  const bool w = unit == "weighted";
  t.columns.push_back({"", "strategy", "strategy", false});
  t.columns.push_back({"", "recovered", "recovered"});
  t.columns.push_back({"", "degraded", "degraded"});
  if (over) t.columns.push_back({"", "over torque limit", "over torque limit"});
  t.columns.push_back({"", "failed", "failed"});
  t.columns.push_back({"", "worst: locked", "worst: locked", false});
  t.columns.push_back({"", w ? "worst \\|dF\\| (weighted)" : "worst \\|dF\\| (" + unit + ")",
                       w ? "worst $\\|\\Delta F\\|$ (weighted)" : "worst $\\|\\Delta F\\|$ (" + tex_norm_unit(d) + ")"});
  for (const StrategyCounts& c : d.counts) {
    std::vector<Cell> cells = {word(words(c.strategy)), word(std::to_string(c.recoverable)),
                               word(std::to_string(c.degraded))};
    if (over) cells.push_back(c.over_torque_limit >= 0 ? word(std::to_string(c.over_torque_limit)) : dash());
    cells.push_back(word(std::to_string(c.failed)));
    cells.push_back(c.has_worst ? word(locked_label(c.worst)) : dash());
    cells.push_back(c.has_worst ? number(c.worst_final_jump) : dash());
    t.add(std::move(cells));
  }
  return t;
}

std::vector<std::string> summary_lines(const Document& d) {
  std::string line = std::to_string(d.fault_sets) + (d.fault_sets == 1 ? " fault set" : " fault sets");
  if (d.has_worst_jump) {
    const std::string unit = norm_unit(d);
    line += "; largest jump at the fault: " + fixed(d.worst_jump_at_fault) +
            (unit == "weighted" ? " (weighted norm, " : " " + unit + " (") + locked_words(d.worst_jump_locked) + ")";
  }
  return {line};
}

// ---- the two formats ---------------------------------------------------------------------------

std::vector<Table> tables(const Document& d, bool& bold_used) {
  bold_used = false;
  if (d.has_summary) return {ranking_table(d), summary_table(d)};
  Table forces = forces_table(d);
  Table torques = torques_table(d, bold_used);
  return {forces, torques};
}

std::string markdown_of(const Document& d) {
  bool bold = false;
  const std::vector<Table> ts = tables(d, bold);
  // Paragraphs of one line each, then the tables, then the notes: blank lines between them.
  std::string text;
  for (const std::string& line : preamble(d)) {
    if (!text.empty()) text += '\n';
    text += md_escape(line);
    text += '\n';
  }
  for (const Table& t : ts) {
    text += '\n';
    text += markdown(t);
  }
  std::vector<std::string> lines = d.has_summary ? summary_lines(d) : std::vector<std::string>{};
  for (const std::string& n : notes(d, bold)) lines.push_back(n);
  for (const std::string& line : lines) {
    text += '\n';
    text += md_escape(line);
    text += '\n';
  }
  return text;
}

std::string latex_of(const Document& d) {
  bool bold = false;
  const std::vector<Table> ts = tables(d, bold);
  std::string text;
  for (const std::string& line : preamble(d)) text += tex_comment(line);
  std::vector<std::string> lines = d.has_summary ? summary_lines(d) : std::vector<std::string>{};
  for (const std::string& n : notes(d, bold)) lines.push_back(n);
  for (const std::string& line : lines) text += tex_comment(line);
  text +=
      "% booktabs rules (\\usepackage{booktabs}); without the package they fall back to \\hline\n"
      "\\providecommand{\\toprule}{\\hline}\n"
      "\\providecommand{\\midrule}{\\hline}\n"
      "\\providecommand{\\bottomrule}{\\hline}\n";
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (i > 0) text += '\n';
    text += latex(ts[i]);
  }
  return text;
}

Json parse(const std::string& json) {
  try {
    return Json::parse(json);
  } catch (const Json::parse_error& e) {
    throw std::invalid_argument(std::string("document: not JSON: ") + e.what());
  }
}

}  // namespace

std::string document_to_markdown(const std::string& json) { return markdown_of(read(parse(json))); }
std::string document_to_latex(const std::string& json) { return latex_of(read(parse(json))); }
std::string to_markdown(const Report& report) { return document_to_markdown(to_json(report)); }
std::string to_latex(const Report& report) { return document_to_latex(to_json(report)); }

}  // namespace ftforce::report
