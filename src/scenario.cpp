// scenario.cpp — the scenario file: YAML (yaml-cpp) to a validated Scenario. Every problem
// is one ScenarioError naming the file, the line and the key path (see scenario.hpp and
// docs/scenario-format.md). Nothing the file says is ignored: unknown keys, duplicate keys,
// extra documents and settings without effect are errors or warnings.
#include "ftforce/scenario.hpp"

#include "ftforce/input.hpp"
#include "ftforce/number.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"
#include "text.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

namespace ftforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegree = std::numbers::pi / 180.0;

using detail::in_quotes;
using detail::printable;

// The key path is the file's text (unknown keys included): escaped like quoted names. The
// problem quotes names through in_quotes already; escaping it again changes nothing there
// and keeps any other text (a URDF loader's message) on one line too.
std::string format_message(const std::string& source, int line, const std::string& key,
                           const std::string& problem) {
  std::string text = printable(source);
  if (line > 0) text += ":" + std::to_string(line);
  text += ": ";
  if (!key.empty()) text += printable(detail::shortened(key)) + ": ";
  return text + printable(problem);
}

std::string join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// Shortest form that reads back as the same double, for messages.
std::string number_text(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (value == 0.0) value = 0.0;  // no "-0"
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// Edit distance (optimal string alignment: insertions, deletions, substitutions and
// transpositions of neighbours count 1), case-insensitive, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same(a[i - 1], b[j - 1]) ? 0u : 1u)});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

// The closest candidate when it is close enough to be a plausible typo, else empty.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  // No typo of a key or a name is that long; the edit distance of a 5 MB word would take seconds.
  if (word.size() > detail::kEchoLimit) return {};
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // Close enough to be a typo: one edit for short words, a third of the length for long ones.
  const std::size_t close = std::max<std::size_t>(1, std::min(word.size(), best.size()) / 3);
  if (best_distance <= close && best_distance < word.size()) return best;
  // A word that begins with a candidate, or the start of one ("degrees" for "deg").
  for (const std::string& c : candidates) {
    const std::size_t n = std::min(word.size(), c.size());
    if (n >= 3 && edit_distance(word.substr(0, n), c.substr(0, n)) == 0) return c;
  }
  return {};
}

// "(did you mean 'x'?)" or "(one of: a, b, c)".
std::string choices_hint(const std::string& word, const std::vector<std::string>& candidates,
                         const std::string& list_label = "one of") {
  const std::string near = nearest(word, candidates);
  if (!near.empty()) return "(did you mean " + in_quotes(near) + "?)";
  return "(" + list_label + ": " + join(candidates) + ")";
}

// A YAML node with where it came from: its key path and line (1-based, 0 unknown).
struct Item {
  YAML::Node node;
  std::string path;
  int line = 0;      // the value's own line (where its text starts)
  int key_line = 0;  // the line of the key that introduced it (maps), else == line
};

int mark_line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

const char* type_name(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "an empty value";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "?";
}

// What a node is, for "expected X, got Y".
std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return in_quotes(node.Scalar());
  return type_name(node);
}

// Quoted ('5', "5") or explicitly tagged !!str scalars are strings, never numbers.
bool is_string_scalar(const YAML::Node& node) {
  return node.IsScalar() && (node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str");
}

// ---- documents ----------------------------------------------------------------------------

// Records where each document and its first node start; builds nothing.
class DocumentMarks final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    start = mark;
    first_node = mark;
    seen_node = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

  YAML::Mark start;       // the document's first token (its "---" if it has one)
  YAML::Mark first_node;  // its top node, where the old YAML::LoadAll nodes had their mark
  bool seen_node = false;

 private:
  void node(const YAML::Mark& mark) {
    if (!seen_node) first_node = mark;
    seen_node = true;
  }
};

struct DocumentCount {
  std::size_t documents = 0;
  int second_line = 0;    // 1-based line of the second document's top node, 0 unknown
  bool stuck = false;     // yaml-cpp stopped making progress (see count_documents)
  YAML::Mark stuck_at;
};

// How many documents the text holds, parsed without building nodes. Not YAML::LoadAll:
// yaml-cpp 0.7 (Debian 12) loops there forever on a stray ',' outside a flow collection
// (jbeder/yaml-cpp#1040): HandleNextDocument reports a null document without consuming the
// token, again and again. A document that starts where the previous one started consumed
// nothing, so the parser is stuck; every other document moves on, so the count is finite.
DocumentCount count_documents(const std::string& text) {
  DocumentCount count;
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentMarks marks;
  std::optional<int> previous_start;
  while (parser.HandleNextDocument(marks)) {
    if (previous_start && marks.start.pos == *previous_start) {
      count.stuck = true;
      count.stuck_at = marks.start;
      return count;
    }
    previous_start = marks.start.pos;
    if (++count.documents == 2) count.second_line = marks.first_node.line >= 0 ? marks.first_node.line + 1 : 0;
  }
  return count;
}

enum class Infinity { None, Positive, Negative, Both };

class Parser {
 public:
  Parser(std::string source, std::string base_dir) : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  Scenario parse(const std::string& text);

 private:
  // ---- errors -------------------------------------------------------------------------
  [[noreturn]] void fail(int line, const std::string& key, const std::string& problem) const {
    throw ScenarioError(source_, line, key, problem);
  }
  [[noreturn]] void fail(const Item& item, const std::string& problem) const { fail(item.line, item.path, problem); }

  // ---- structure ----------------------------------------------------------------------
  Item child_item(const Item& parent, const YAML::Node& key, const YAML::Node& value) const {
    Item item;
    item.node = value;
    item.path = parent.path.empty() ? key.Scalar() : parent.path + "." + key.Scalar();
    item.key_line = mark_line(key);
    // A null value's mark points past the key (often at the next line): use the key's line.
    item.line = (value.IsNull() || mark_line(value) == 0) ? item.key_line : mark_line(value);
    return item;
  }

  void expect_map(const Item& item, const std::string& what) const {
    if (!item.node.IsMap()) fail(item, "expected " + what + ", got " + describe(item.node));
  }

  // Checks a map's keys: scalars, no duplicates, each one of `allowed`.
  void check_keys(const Item& map, const std::vector<std::string>& allowed) const {
    std::vector<std::string> seen;
    for (const auto& entry : map.node) {
      const YAML::Node key = entry.first;
      if (!key.IsScalar()) {
        fail(mark_line(key), map.path, "a key must be a plain name, got " + std::string(type_name(key)));
      }
      const std::string name = key.Scalar();
      const std::string path = map.path.empty() ? name : map.path + "." + name;
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        const std::string near = nearest(name, allowed);
        const std::string hint = near.empty() ? "(valid keys" + std::string(map.path.empty() ? "" : " under " + map.path) +
                                                    ": " + join(allowed) + ")"
                                              : "(did you mean " + in_quotes(near) + "?)";
        fail(mark_line(key), path, "unknown key " + in_quotes(path) + " " + hint);
      }
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
        fail(mark_line(key), path, "key " + in_quotes(path) + " is given twice");
      }
      seen.push_back(name);
    }
  }

  std::optional<Item> find(const Item& map, const std::string& name) const {
    for (const auto& entry : map.node) {
      const YAML::Node key = entry.first;
      if (key.IsScalar() && key.Scalar() == name) return child_item(map, key, entry.second);
    }
    return std::nullopt;
  }

  Item require(const Item& map, const std::string& name, const std::string& hint) const {
    std::optional<Item> item = find(map, name);
    if (!item) {
      const std::string path = map.path.empty() ? name : map.path + "." + name;
      fail(map.key_line, path, "missing required key" + (hint.empty() ? std::string{} : " (" + hint + ")"));
    }
    return *item;
  }

  std::vector<Item> list(const Item& item, const std::string& what) const {
    if (!item.node.IsSequence()) fail(item, "expected " + what + ", got " + describe(item.node));
    std::vector<Item> out;
    std::size_t index = 0;
    for (auto it = item.node.begin(); it != item.node.end(); ++it, ++index) {
      Item element;
      element.node = static_cast<const YAML::Node&>(*it);
      element.path = item.path + "[" + std::to_string(index) + "]";
      element.line = mark_line(*it) > 0 && !it->IsNull() ? mark_line(*it) : item.line;
      element.key_line = element.line;
      out.push_back(element);
    }
    return out;
  }

  // ---- scalars ------------------------------------------------------------------------
  std::string text(const Item& item, const std::string& what) const {
    if (!item.node.IsScalar() || item.node.Scalar().empty()) {
      fail(item, "expected " + what + ", got " + describe(item.node));
    }
    return item.node.Scalar();
  }

  // A word from a fixed vocabulary (frame, strategy, ...).
  std::string word(const Item& item, const std::string& what, const std::vector<std::string>& valid) const {
    const std::string value = text(item, what);
    if (std::find(valid.begin(), valid.end(), value) == valid.end()) {
      fail(item, "unknown " + what + " " + in_quotes(value) + " " + choices_hint(value, valid));
    }
    return value;
  }

  bool boolean(const Item& item) const {
    if (is_string_scalar(item.node)) fail(item, "expected true or false, got the quoted string " + in_quotes(item.node.Scalar()));
    if (!item.node.IsScalar()) fail(item, "expected true or false, got " + describe(item.node));
    bool value = false;
    if (!YAML::convert<bool>::decode(item.node, value)) {
      fail(item, "expected true or false, got " + describe(item.node));
    }
    return value;
  }

  double number(const Item& item, Infinity infinity = Infinity::None) const {
    if (!item.node.IsScalar()) fail(item, "expected a number, got " + describe(item.node));
    if (is_string_scalar(item.node)) {
      fail(item, "expected a number, got the quoted string " + in_quotes(item.node.Scalar()));
    }
    // The same reader as the command line's (ftforce/number.hpp).
    const NumberText read = read_number(item.node.Scalar());
    if (!read.ok) {
      if (read.problem == "is not a number") fail(item, "expected a number, got " + describe(item.node));
      fail(item, in_quotes(item.node.Scalar()) + " " + read.problem);
    }
    const double value = read.value;
    if (std::isfinite(value) && std::abs(value) > largest_.magnitude) {
      largest_ = {std::abs(value), item.path, item.line, detail::shortened(item.node.Scalar())};
    }
    if (std::isnan(value)) fail(item, "must be a number, got .nan");
    if (std::isinf(value)) {
      const bool ok = infinity == Infinity::Both || (infinity == Infinity::Positive && value > 0) ||
                      (infinity == Infinity::Negative && value < 0);
      if (!ok) {
        std::string allowed;
        if (infinity == Infinity::Positive) allowed = " (only .inf, for no bound, is allowed here)";
        if (infinity == Infinity::Negative) allowed = " (only -.inf, for no bound, is allowed here)";
        fail(item, "must be a finite number, got " + number_text(value) + allowed);
      }
    }
    return value;
  }

  // A list of exactly `size` numbers; `why` says where the size comes from.
  std::vector<double> numbers(const Item& item, std::size_t size, const std::string& why,
                              Infinity infinity = Infinity::None) const {
    const std::vector<Item> items = list(item, "a list of " + std::to_string(size) + " numbers");
    if (items.size() != size) {
      fail(item, "needs " + std::to_string(size) + " value" + (size == 1 ? "" : "s") + " (" + why + "), got " +
                     std::to_string(items.size()));
    }
    std::vector<double> out;
    for (const Item& element : items) out.push_back(number(element, infinity));
    return out;
  }

  // A joint given by its 1-based number or its name; returns the 0-based chain index.
  int joint_ref(const Item& item, const Chain& chain) const {
    if (!item.node.IsScalar()) {
      fail(item, "expected a joint number 1.." + std::to_string(chain.dof()) + " or a joint name, got " +
                     describe(item.node));
    }
    const std::string value = item.node.Scalar();
    if (!is_string_scalar(item.node)) {
      long long number = 0;
      const char* begin = value.data();
      const char* end = value.data() + value.size();
      const auto [ptr, ec] = std::from_chars(begin, end, number);
      if (ec == std::errc{} && ptr == end) {
        if (number < 1 || number > chain.dof()) {
          fail(item, "joint " + value + " is out of range 1.." + std::to_string(chain.dof()));
        }
        return static_cast<int>(number - 1);
      }
    }
    const int index = chain.joint_index(value);
    if (index < 0) {
      std::vector<std::string> names;
      for (const Joint& joint : chain.joints()) names.push_back(joint.name);
      fail(item, "no joint " + in_quotes(value) + " in robot " + in_quotes(chain.name()) + " " +
                     choices_hint(value, names, "joint numbers 1.." + std::to_string(chain.dof()) + " or names"));
    }
    return index;
  }

  // ---- sections -----------------------------------------------------------------------
  AngleUnit parse_angle_unit(const Item& root);
  void parse_robot(const Item& item);
  Chain builtin_robot(const Item& item);
  Chain urdf_robot(const Item& item);
  Chain inline_robot(const Item& item);
  Joint inline_joint(const Item& item, DhConvention convention);
  void torque_limit(const Item& item, double& min, double& max) const;
  JointVector parse_q(const Item& item, const Chain& chain);
  ForceTask parse_task(const std::optional<Item>& item, const Chain& chain);
  void parse_manipulator(const Item& item, Scenario& s);
  void parse_human(const Item& item, Scenario& s);
  void parse_faults(const Item& item, Scenario& s);
  void parse_simulation(const Item& item, Scenario& s);
  double positive(const Item& item, const std::string& unit) const;
  double non_negative(const Item& item, const std::string& unit) const;
  double duration(const Item& item, bool allow_zero) const;

  std::string task_joints_text(const std::vector<int>& joints) const {
    std::vector<std::string> numbers;
    for (int j : joints) numbers.push_back(std::to_string(j + 1));
    return "[" + join(numbers) + "]";
  }

  std::string source_;
  std::string base_dir_;
  double angle_factor_ = 1.0;   // file angle unit -> rad
  std::string angle_name_ = "rad";
  RobotSource robot_;
  std::optional<Chain> chain_;
  std::vector<std::string> warnings_;
  mutable Scenario::Largest largest_;  // the number of largest magnitude read so far
};

// ---- the robot ---------------------------------------------------------------------------

Chain Parser::builtin_robot(const Item& item) {
  const std::string name = text(item, "a built-in robot name, an inline table or {urdf: PATH}");
  const std::vector<std::string>& names = robots::names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    const std::string near = nearest(name, names);
    fail(item, "unknown robot " + in_quotes(name) + (near.empty() ? "" : " (did you mean " + in_quotes(near) + "?)") +
                   "; built-in robots: " + join(names) + "; or give an inline DH table or {urdf: PATH}");
  }
  robot_.kind = RobotSource::Kind::BuiltIn;
  robot_.name = name;
  return robots::by_name(name);
}

Chain Parser::urdf_robot(const Item& item) {
  check_keys(item, {"urdf", "base", "tip"});
  const Item path_item = *find(item, "urdf");
  const std::string path = text(path_item, "a URDF file: a path or a bundled file name");
  urdf::Options options;
  if (std::optional<Item> base = find(item, "base")) options.base_link = text(*base, "a link name");
  if (std::optional<Item> tip = find(item, "tip")) options.tip_link = text(*tip, "a link name");
  try {
    // A path first (relative to the scenario's folder), then a bundled file name, whose
    // entry brings the arm's base and tip where the file gives none.
    bundled::LocatedUrdf located;
    urdf::LoadReport report = urdf::load_named(path, options, base_dir_, &located);
    robot_.kind = RobotSource::Kind::Urdf;
    robot_.name = report.chain.name();
    robot_.urdf_path = path;
    robot_.urdf_file = located.path;
    robot_.urdf_bundled = located.in_bundled_folder;
    robot_.base_link = report.base_link;
    robot_.tip_link = report.tip_link;
    for (const std::string& warning : report.warnings) warnings_.push_back("robot.urdf: " + warning);
    return std::move(report.chain);
  } catch (const std::invalid_argument& e) {
    // The file parsed but the request (links, joints) cannot be met.
    fail(item.key_line, item.path, e.what());
  } catch (const std::exception& e) {
    fail(path_item, e.what());
  }
}

void Parser::torque_limit(const Item& item, double& min, double& max) const {
  if (item.node.IsMap()) {
    check_keys(item, {"min", "max"});
    min = number(require(item, "min", "N m; -.inf for none"), Infinity::Negative);
    max = number(require(item, "max", "N m; .inf for none"), Infinity::Positive);
    if (min > max) {
      fail(item, "min " + number_text(min) + " is greater than max " + number_text(max));
    }
    return;
  }
  if (!item.node.IsScalar()) {
    fail(item, "expected a number (symmetric limit) or {min: ..., max: ...}, got " + describe(item.node));
  }
  const double limit = number(item, Infinity::Positive);
  if (limit < 0) fail(item, "a symmetric limit must be >= 0, got " + number_text(limit));
  min = -limit;
  max = limit;
}

Joint Parser::inline_joint(const Item& item, DhConvention convention) {
  expect_map(item, "a map such as {type: revolute, a: 0.5, alpha: 0, d: 0.05}");
  check_keys(item, {"type", "name", "a", "alpha", "d", "theta", "offset", "q_min", "q_max", "torque_limit",
                    "mass", "com"});
  const std::string type = word(require(item, "type", "revolute or prismatic"), "joint type", {"revolute", "prismatic"});
  DhRow row;
  row.type = type == "revolute" ? JointType::Revolute : JointType::Prismatic;
  const bool revolute = row.type == JointType::Revolute;
  const std::string a_hint = convention == DhConvention::Standard ? "m, a_i" : "m, a_{i-1} (modified DH)";
  const std::string alpha_hint =
      (convention == DhConvention::Standard ? "alpha_i in " : "alpha_{i-1} (modified DH) in ") + angle_name_;
  row.a = number(require(item, "a", a_hint));
  row.alpha = number(require(item, "alpha", alpha_hint)) * angle_factor_;
  if (revolute) {
    if (std::optional<Item> theta = find(item, "theta")) {
      fail(*theta, "a revolute joint's theta is its variable q; use 'offset' for a constant angle");
    }
    row.d = number(require(item, "d", "m"));
  } else {
    if (std::optional<Item> d = find(item, "d")) {
      fail(*d, "a prismatic joint's d is its variable q; use 'offset' for a constant length");
    }
    row.theta = number(require(item, "theta", "the fixed angle of a prismatic joint, in " + angle_name_)) * angle_factor_;
  }
  const double q_factor = revolute ? angle_factor_ : 1.0;
  if (std::optional<Item> offset = find(item, "offset")) row.offset = number(*offset) * q_factor;

  Joint joint = dh_joint(convention, row);
  if (std::optional<Item> name = find(item, "name")) joint.name = text(*name, "a joint name");
  if (std::optional<Item> q_min = find(item, "q_min")) joint.q_min = number(*q_min, Infinity::Negative) * q_factor;
  if (std::optional<Item> q_max = find(item, "q_max")) joint.q_max = number(*q_max, Infinity::Positive) * q_factor;
  if (joint.q_min > joint.q_max) {
    fail(item, "q_min " + number_text(joint.q_min / q_factor) + " is greater than q_max " +
                   number_text(joint.q_max / q_factor));
  }
  if (std::optional<Item> limit = find(item, "torque_limit")) torque_limit(*limit, joint.torque_min, joint.torque_max);
  std::optional<Item> mass = find(item, "mass");
  std::optional<Item> com = find(item, "com");
  if (com && !mass) fail(*com, "a centre of mass needs the link's mass (add 'mass')");
  if (mass) {
    Inertial inertial;
    inertial.mass = number(*mass);
    if (inertial.mass < 0) fail(*mass, "must be >= 0 kg, got " + number_text(inertial.mass));
    if (com) {
      const std::vector<double> c = numbers(*com, 3, "x, y, z in m in the link frame");
      inertial.com = Eigen::Vector3d(c[0], c[1], c[2]);
    }
    joint.inertial = inertial;
  }
  return joint;
}

Chain Parser::inline_robot(const Item& item) {
  check_keys(item, {"name", "convention", "joints"});
  std::string name = "inline";
  if (std::optional<Item> n = find(item, "name")) name = text(*n, "a robot name");
  const std::string convention_text =
      word(require(item, "convention", "standard or modified"), "DH convention", {"standard", "modified"});
  const DhConvention convention = convention_text == "standard" ? DhConvention::Standard : DhConvention::Modified;
  const Item joints_item = require(item, "joints", "one DH row per joint");
  const std::vector<Item> rows = list(joints_item, "a list of joints (one DH row each)");
  if (rows.empty()) fail(joints_item, "the list is empty: a robot needs at least one joint");
  if (rows.size() > static_cast<std::size_t>(kMaxDof)) {
    fail(joints_item, "has " + std::to_string(rows.size()) + " joints; at most " + std::to_string(kMaxDof) +
                          " are supported");
  }
  std::vector<Joint> joints;
  int with_mass = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Joint joint = inline_joint(rows[i], convention);
    if (joint.name.empty()) joint.name = "joint" + std::to_string(i + 1);
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (joints[k].name == joint.name) {
        fail(rows[i], "joint name " + in_quotes(joint.name) + " is already used by joint " + std::to_string(k + 1));
      }
    }
    with_mass += joint.inertial ? 1 : 0;
    joints.push_back(std::move(joint));
  }
  if (with_mass != 0 && with_mass != static_cast<int>(joints.size())) {
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (!joints[i].inertial) {
        fail(rows[i], "joint " + std::to_string(i + 1) +
                          " has no mass while others have one; give every link a mass (0 for massless) or none");
      }
    }
  }
  robot_.kind = RobotSource::Kind::Inline;
  robot_.name = name;
  robot_.convention = convention;
  try {
    return Chain(name, std::move(joints), Transform::Identity(), Transform::Identity(),
                 "inline " + convention_text + " DH table, " + source_);
  } catch (const std::invalid_argument& e) {
    fail(item.key_line, item.path, e.what());
  }
}

void Parser::parse_robot(const Item& item) {
  if (item.node.IsScalar()) {
    chain_.emplace(builtin_robot(item));
  } else if (item.node.IsMap()) {
    chain_.emplace(find(item, "urdf") ? urdf_robot(item) : inline_robot(item));
  } else {
    fail(item, "expected a built-in robot name, an inline DH table or {urdf: PATH}, got " + describe(item.node));
  }
}

AngleUnit Parser::parse_angle_unit(const Item& root) {
  const Item item = require(root, "angle_unit",
                            "deg or rad: the unit of q and of the inline DH angles; there is no default");
  const std::string unit = word(item, "angle unit", {"deg", "rad"});
  angle_factor_ = unit == "deg" ? kDegree : 1.0;
  angle_name_ = unit;
  return unit == "deg" ? AngleUnit::Degree : AngleUnit::Radian;
}

JointVector Parser::parse_q(const Item& item, const Chain& chain) {
  const std::vector<double> values =
      numbers(item, static_cast<std::size_t>(chain.dof()),
              "one per joint of " + in_quotes(chain.name()) + ", which has " + std::to_string(chain.dof()));
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& joint = chain.joint(i);
    const bool revolute = joint.type == JointType::Revolute;
    const double value = values[static_cast<std::size_t>(i)];
    q[i] = revolute ? value * angle_factor_ : value;
    if (q[i] < joint.q_min || q[i] > joint.q_max) {
      const double factor = revolute ? angle_factor_ : 1.0;
      const std::string unit = revolute ? angle_name_ : "m";
      warnings_.push_back(item.path + "[" + std::to_string(i) + "]: " + number_text(value) + " " + unit +
                          " is outside the range of joint " + std::to_string(i + 1) + " [" +
                          number_text(joint.q_min / factor) + ", " + number_text(joint.q_max / factor) + "] " + unit);
    }
  }
  return q;
}

ForceTask Parser::parse_task(const std::optional<Item>& item, const Chain& chain) {
  ForceTask task;
  task.frame = Frame::Tool;
  task.components = ForceTask::forces();
  task.joints.clear();
  if (item) {
    expect_map(*item, "a map with frame, components, joints, weights");
    check_keys(*item, {"frame", "components", "joints", "weights"});
    if (std::optional<Item> frame = find(*item, "frame")) {
      task.frame = word(*frame, "frame", {"tool", "base"}) == "tool" ? Frame::Tool : Frame::Base;
    }
    if (std::optional<Item> components = find(*item, "components")) {
      const std::vector<Item> items = list(*components, "a list of components (fx fy fz mx my mz)");
      if (items.empty()) fail(*components, "the list is empty: name at least one of fx fy fz mx my mz");
      task.components.clear();
      const std::vector<std::string> valid = {"fx", "fy", "fz", "mx", "my", "mz"};
      for (const Item& element : items) {
        const Component c = *component_from_string(word(element, "component", valid));
        for (Component earlier : task.components) {
          if (earlier == c) fail(element, "component " + in_quotes(to_string(c)) + " is named twice");
          if (static_cast<int>(earlier) > static_cast<int>(c)) {
            fail(element, "component " + in_quotes(to_string(c)) + " comes after " + in_quotes(to_string(earlier)) +
                              "; list the components in the order fx fy fz mx my mz");
          }
        }
        task.components.push_back(c);
      }
    }
    if (std::optional<Item> joints = find(*item, "joints")) {
      const std::vector<Item> items = list(*joints, "a list of joints (numbers from 1, or names)");
      if (items.empty()) fail(*joints, "the list is empty: name the joints that produce the force (or omit the key for all)");
      for (const Item& element : items) {
        const int j = joint_ref(element, chain);
        for (int earlier : task.joints) {
          if (earlier == j) fail(element, "joint " + std::to_string(j + 1) + " is named twice");
          if (earlier > j) {
            fail(element, "joint " + std::to_string(j + 1) + " comes after joint " + std::to_string(earlier + 1) +
                              "; list the joints in increasing order");
          }
        }
        task.joints.push_back(j);
      }
    }
    if (std::optional<Item> weights = find(*item, "weights")) {
      const std::size_t m = task.components.size();
      task.weights = numbers(*weights, m, "one per task component, task.components has " + std::to_string(m));
      const std::vector<Item> items = list(*weights, "");
      for (std::size_t i = 0; i < m; ++i) {
        if (!(task.weights[i] > 0.0)) fail(items[i], "a weight must be positive, got " + number_text(task.weights[i]));
      }
    }
  }
  try {
    return resolve_task(chain, task);
  } catch (const std::invalid_argument& e) {
    fail(item ? item->key_line : 0, "task", e.what());
  }
}

void Parser::parse_manipulator(const Item& item, Scenario& s) {
  expect_map(item, "a map with force or torque (and optionally torque_limit)");
  check_keys(item, {"force", "torque", "torque_limit"});
  const std::size_t m = s.task.components.size();
  const std::size_t nt = s.task.joints.size();
  std::optional<Item> force = find(item, "force");
  std::optional<Item> torque = find(item, "torque");
  if (force && torque) {
    fail(torque->key_line, torque->path, "give exactly one of manipulator.force and manipulator.torque, not both");
  }
  if (!force && !torque) {
    fail(item.key_line, item.path + ".force",
         "missing: give exactly one of manipulator.force (N, per task component) or manipulator.torque (N m, per task joint)");
  }
  const std::string components_why = "one per task component, task.components has " + std::to_string(m);
  const std::string joints_why = "one per task joint, task.joints " + task_joints_text(s.task.joints);
  if (force) {
    const std::vector<double> v = numbers(*force, m, components_why);
    s.state.manipulator_force = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  } else {
    const std::vector<double> v = numbers(*torque, nt, joints_why);
    s.state.torque = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  if (std::optional<Item> limit = find(item, "torque_limit")) {
    if (limit->node.IsScalar() && !is_string_scalar(limit->node) && limit->node.Scalar() == "none") {
      s.options.no_torque_limits = true;
    } else if (limit->node.IsMap()) {
      check_keys(*limit, {"min", "max"});
      const std::vector<double> lo = numbers(require(*limit, "min", "N m per task joint; -.inf for none"), nt, joints_why,
                                             Infinity::Negative);
      const std::vector<double> hi = numbers(require(*limit, "max", "N m per task joint; .inf for none"), nt, joints_why,
                                             Infinity::Positive);
      for (std::size_t i = 0; i < nt; ++i) {
        if (lo[i] > hi[i]) {
          fail(*limit, "joint " + std::to_string(s.task.joints[i] + 1) + ": min " + number_text(lo[i]) +
                           " is greater than max " + number_text(hi[i]));
        }
      }
      s.options.torque_min = Eigen::Map<const Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(nt));
      s.options.torque_max = Eigen::Map<const Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(nt));
    } else if (limit->node.IsSequence()) {
      const std::vector<double> v = numbers(*limit, nt, joints_why, Infinity::Positive);
      const std::vector<Item> items = list(*limit, "");
      for (std::size_t i = 0; i < nt; ++i) {
        if (v[i] < 0) fail(items[i], "a symmetric limit must be >= 0, got " + number_text(v[i]));
      }
      s.options.torque_max = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(nt));
      s.options.torque_min = -s.options.torque_max;
    } else {
      fail(*limit, "expected {min: [...], max: [...]}, a list of symmetric limits, or none; got " + describe(limit->node));
    }
  }
}

void Parser::parse_human(const Item& item, Scenario& s) {
  expect_map(item, "a map with force and limit");
  check_keys(item, {"force", "limit"});
  const std::size_t m = s.task.components.size();
  const std::string why = "one per task component, task.components has " + std::to_string(m);
  const std::vector<double> force = numbers(require(item, "force", "N, per task component"), m, why);
  s.state.human_force = Eigen::Map<const Eigen::VectorXd>(force.data(), static_cast<Eigen::Index>(m));
  const Item limit = require(item, "limit", "bound on |human force| per component, {min: [...], max: [...]} or none");
  if (limit.node.IsScalar() && !is_string_scalar(limit.node) && limit.node.Scalar() == "none") {
    s.state.human_min.setConstant(static_cast<Eigen::Index>(m), -kInf);
    s.state.human_max.setConstant(static_cast<Eigen::Index>(m), kInf);
  } else if (limit.node.IsMap()) {
    check_keys(limit, {"min", "max"});
    const std::vector<double> lo = numbers(require(limit, "min", "N per component; -.inf for none"), m, why, Infinity::Negative);
    const std::vector<double> hi = numbers(require(limit, "max", "N per component; .inf for none"), m, why, Infinity::Positive);
    for (std::size_t i = 0; i < m; ++i) {
      if (lo[i] > hi[i]) {
        fail(limit, std::string(to_string(s.task.components[i])) + ": min " + number_text(lo[i]) +
                        " is greater than max " + number_text(hi[i]));
      }
    }
    s.state.human_min = Eigen::Map<const Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(m));
    s.state.human_max = Eigen::Map<const Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(m));
  } else if (limit.node.IsSequence()) {
    const std::vector<double> v = numbers(limit, m, why, Infinity::Positive);
    const std::vector<Item> items = list(limit, "");
    for (std::size_t i = 0; i < m; ++i) {
      if (v[i] < 0) {
        fail(items[i], "a symmetric limit must be >= 0, got " + number_text(v[i]) + " (use {min: [...], max: [...]})");
      }
    }
    s.state.human_max = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(m));
    s.state.human_min = -s.state.human_max;
  } else {
    fail(limit, "expected a list of symmetric limits, {min: [...], max: [...]} or none; got " + describe(limit.node));
  }
}

void Parser::parse_faults(const Item& item, Scenario& s) {
  const std::vector<int>& task_joints = s.task.joints;
  if (item.node.IsScalar() && !is_string_scalar(item.node) && item.node.Scalar() == "all") {
    s.all_single_faults = true;
    for (int j : task_joints) s.faults.push_back(FaultSet{j});
    return;
  }
  if (item.node.IsMap()) {
    // {up_to: K}: every set of 1..K locked task joints, by size, then lexicographic.
    check_keys(item, {"up_to"});
    const std::optional<Item> up_to = find(item, "up_to");
    if (!up_to) fail(item, "expected {up_to: K}, K the largest number of joints locked together");
    const int nt = static_cast<int>(task_joints.size());
    const double k = number(*up_to);
    if (k != std::floor(k)) fail(*up_to, "up_to must be a whole number, got " + number_text(k));
    if (k < 1 || k > nt) {
      fail(*up_to, "up_to " + number_text(k) + " is out of range 1.." + std::to_string(nt) + " (the task has " +
                       std::to_string(nt) + " joint" + (nt == 1 ? "" : "s") + ")");
    }
    s.faults_up_to = static_cast<int>(k);
    for (int size = 1; size <= s.faults_up_to; ++size) {
      const std::vector<FaultSet> part = fault_sets(task_joints, size);
      s.faults.insert(s.faults.end(), part.begin(), part.end());
    }
    return;
  }
  if (!item.node.IsSequence()) {
    fail(item, "expected a list of fault sets such as [[2], [1, 3]], {up_to: K}, or the word all; got " +
                   describe(item.node));
  }
  const std::vector<Item> entries = list(item, "a list of fault sets");
  if (entries.empty()) fail(item, "the list is empty: give at least one fault set, such as [2], or the word all");
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const Item& entry = entries[e];
    if (!entry.node.IsSequence()) {
      fail(entry, "expected a list of the joints locked together, such as [2] (write [[2], [3]] for two faults, "
                  "[[2, 3]] for one fault of two joints); got " + describe(entry.node));
    }
    const std::vector<Item> joints = list(entry, "");
    if (joints.empty()) fail(entry, "the fault set is empty: name at least one locked joint");
    FaultSet set;
    for (const Item& element : joints) {
      const int j = joint_ref(element, s.chain);
      if (set.contains(j)) fail(element, "joint " + std::to_string(j + 1) + " is named twice");
      if (std::find(task_joints.begin(), task_joints.end(), j) == task_joints.end()) {
        fail(element, "joint " + std::to_string(j + 1) + " is not one of task.joints " + task_joints_text(task_joints) +
                          "; only joints that produce the force can lock in this model");
      }
      set.add(j);
    }
    for (std::size_t k = 0; k < e; ++k) {
      if (s.faults[k] == set) {
        fail(entry, "locks the same joints " + set.to_string() + " as faults[" + std::to_string(k) + "]");
      }
    }
    s.faults.push_back(set);
  }
}

// ---- the simulation (ftforce simulate; solve, faults and sweep ignore it) -------------------

double Parser::duration(const Item& item, bool allow_zero) const {
  const double value = number(item);
  if (allow_zero ? value < 0.0 : value <= 0.0) {
    fail(item, std::string("must be ") + (allow_zero ? ">= 0" : "> 0") + " s, got " + number_text(value));
  }
  return value;
}

double Parser::positive(const Item& item, const std::string& unit) const {
  const double value = number(item);
  if (!(value > 0.0) || !std::isfinite(value)) fail(item, "must be > 0 " + unit + " and finite, got " + number_text(value));
  return value;
}

double Parser::non_negative(const Item& item, const std::string& unit) const {
  const double value = number(item);
  if (!(value >= 0.0) || !std::isfinite(value)) fail(item, "must be >= 0 " + unit + " and finite, got " + number_text(value));
  return value;
}

void Parser::parse_simulation(const Item& item, Scenario& s) {
  expect_map(item, "a map (duration, timestep, gravity, hold, fault, detection_delay, strategy, human, controller)");
  check_keys(item, {"duration", "timestep", "gravity", "hold", "fault", "detection_delay", "strategy", "human",
                    "controller", "motion_tolerance"});
  sim::Settings out;
  if (std::optional<Item> d = find(item, "duration")) out.duration = duration(*d, false);
  if (std::optional<Item> dt = find(item, "timestep")) {
    out.timestep = duration(*dt, false);
    if (out.timestep > 0.01) fail(*dt, "must be <= 0.01 s for a stable simulation, got " + number_text(out.timestep));
  }
  if (out.duration / out.timestep > 1.0e7) {
    fail(item, "duration / timestep is " + number_text(out.duration / out.timestep) + " steps; at most 1e7");
  }
  if (std::optional<Item> g = find(item, "gravity")) {
    out.gravity = boolean(*g);
  }
  if (std::optional<Item> hold = find(item, "hold")) {
    expect_map(*hold, "a map such as {type: point, stiffness: 1.0e8, damping_ratio: 1}");
    check_keys(*hold, {"type", "stiffness", "rotational_stiffness", "damping_ratio", "normal", "friction"});
    const std::string type = word(require(*hold, "type", "point, weld or wall"), "hold type", {"point", "weld", "wall"});
    out.hold.type = type == "point" ? sim::HoldType::Point : type == "weld" ? sim::HoldType::Weld : sim::HoldType::Wall;
    out.hold_given = true;
    if (std::optional<Item> k = find(*hold, "stiffness")) out.hold.stiffness = positive(*k, "N/m");
    if (std::optional<Item> k = find(*hold, "rotational_stiffness")) {
      if (out.hold.type != sim::HoldType::Weld) fail(*k, "only a weld hold has a rotational stiffness");
      out.hold.rotational_stiffness = positive(*k, "N m/rad");
    }
    if (std::optional<Item> z = find(*hold, "damping_ratio")) out.hold.damping_ratio = non_negative(*z, "");
    std::optional<Item> normal = find(*hold, "normal");
    std::optional<Item> friction = find(*hold, "friction");
    if (out.hold.type == sim::HoldType::Wall) {
      if (!normal) fail(hold->key_line, hold->path + ".normal", "missing required key (the wall's normal, base frame, towards the robot)");
      const std::vector<double> v = numbers(*normal, 3, "x, y, z in the base frame");
      const Eigen::Vector3d n(v[0], v[1], v[2]);
      if (!(n.norm() > 1e-9)) fail(*normal, "must not be the zero vector");
      out.hold.normal = n.normalized();
      if (friction) {
        out.hold.friction = number(*friction);
        if (out.hold.friction < 0.0) fail(*friction, "must be >= 0, got " + number_text(out.hold.friction));
      }
    } else {
      if (normal) fail(*normal, "only a wall hold has a normal");
      if (friction) fail(*friction, "only a wall hold has a friction");
    }
    const bool moments = std::any_of(s.task.components.begin(), s.task.components.end(),
                                     [](Component c) { return static_cast<int>(c) >= 3; });
    if (moments && out.hold.type != sim::HoldType::Weld) {
      fail(*hold, "a " + type + " hold transmits no moment, and the task has moment components (use type: weld)");
    }
  }
  const Item fault = require(item, "fault", "{joints: [2], at: 0.5, kind: task_torque_loss}");
  expect_map(fault, "a map such as {joints: [2], at: 0.5, kind: task_torque_loss}");
  check_keys(fault, {"joints", "at", "kind", "brake"});
  const Item joints = require(fault, "joints", "the failing joints, e.g. [2]");
  const std::vector<Item> entries = list(joints, "a list of joints, e.g. [2]");
  if (entries.empty()) fail(joints, "the list is empty: name the failing joint(s)");
  for (const Item& entry : entries) {
    const int j = joint_ref(entry, s.chain);
    if (std::find(s.task.joints.begin(), s.task.joints.end(), j) == s.task.joints.end()) {
      fail(entry, "joint " + std::to_string(j + 1) + " does not produce the task force (task joints " +
                      task_joints_text(s.task.joints) + ")");
    }
    if (out.fault.joints.contains(j)) fail(entry, "joint " + std::to_string(j + 1) + " is named twice");
    out.fault.joints.add(j);
  }
  if (out.fault.joints.size() >= static_cast<int>(s.task.joints.size())) {
    fail(joints, "every task joint fails: nothing is left to compensate");
  }
  // > 0: the force before the fault is read on the steps before it.
  if (std::optional<Item> at = find(fault, "at")) out.fault.at = duration(*at, false);
  if (out.fault.at >= out.duration) {
    fail(find(fault, "at") ? find(fault, "at")->line : fault.line, fault.path + ".at",
         "the fault at " + number_text(out.fault.at) + " s must come before the end (duration " +
             number_text(out.duration) + " s)");
  }
  if (std::optional<Item> kind = find(fault, "kind")) {
    const std::string k = word(*kind, "fault kind", {"task_torque_loss", "torque_loss", "brake"});
    out.fault.kind = k == "task_torque_loss" ? sim::FaultKind::TaskTorqueLoss
                     : k == "torque_loss"    ? sim::FaultKind::TorqueLoss
                                             : sim::FaultKind::Brake;
  }
  if (std::optional<Item> brake = find(fault, "brake")) {
    if (out.fault.kind != sim::FaultKind::Brake) fail(*brake, "only kind: brake has a brake");
    expect_map(*brake, "a map such as {stiffness: 1.0e6, damping_ratio: 1}");
    check_keys(*brake, {"stiffness", "damping_ratio"});
    if (std::optional<Item> k = find(*brake, "stiffness")) out.fault.brake.stiffness = positive(*k, "N m/rad");
    if (std::optional<Item> z = find(*brake, "damping_ratio")) out.fault.brake.damping_ratio = non_negative(*z, "");
  }
  if (std::optional<Item> delay = find(item, "detection_delay")) out.detection_delay = duration(*delay, true);
  if (std::optional<Item> strategy = find(item, "strategy")) {
    const std::string name = word(*strategy, "strategy", {"robot_first", "human_first", "optimal"});
    out.strategy = *strategy_from_string(name.c_str());
  }
  if (std::optional<Item> human = find(item, "human")) {
    expect_map(*human, "a map such as {reaction_time: 0.2, time_constant: 0.1, stiffness: 500, damping: 20}");
    check_keys(*human, {"reaction_time", "time_constant", "stiffness", "damping", "rotational_stiffness",
                        "rotational_damping"});
    if (std::optional<Item> r = find(*human, "reaction_time")) out.human.reaction_time = duration(*r, true);
    if (std::optional<Item> tc = find(*human, "time_constant")) out.human.time_constant = duration(*tc, true);
    if (std::optional<Item> k = find(*human, "stiffness")) out.human.stiffness = non_negative(*k, "N/m");
    if (std::optional<Item> b = find(*human, "damping")) out.human.damping = non_negative(*b, "N s/m");
    if (std::optional<Item> k = find(*human, "rotational_stiffness")) out.human.rotational_stiffness = non_negative(*k, "N m/rad");
    if (std::optional<Item> b = find(*human, "rotational_damping")) out.human.rotational_damping = non_negative(*b, "N m s/rad");
  }
  if (std::optional<Item> controller = find(item, "controller")) {
    expect_map(*controller, "a map such as {gravity_compensation: true, ramp: 0.0}");
    check_keys(*controller, {"gravity_compensation", "ramp", "rate", "null_space", "null_stiffness", "null_damping"});
    if (std::optional<Item> g = find(*controller, "gravity_compensation")) out.controller.gravity_compensation = boolean(*g);
    if (std::optional<Item> r = find(*controller, "ramp")) out.controller.ramp = duration(*r, true);
    if (std::optional<Item> r = find(*controller, "rate")) {
      out.controller.rate = number(*r);
      std::size_t steps = 1;
      switch (sim::control_rate_fit(out.controller.rate, out.timestep, steps)) {
        case sim::RateFit::Fits: break;
        case sim::RateFit::NotPositive: fail(*r, "must be > 0 Hz, got " + number_text(out.controller.rate));
        case sim::RateFit::FasterThanPhysics:
          fail(*r, number_text(out.controller.rate) + " Hz is faster than the physics (timestep " +
                       number_text(out.timestep) + " s: at most " + number_text(1.0 / out.timestep) + " Hz)");
        case sim::RateFit::NotWholeSteps:
          fail(*r, "1 / rate = " + number_text(1.0 / out.controller.rate) +
                       " s is not a whole number of timesteps (" + number_text(out.timestep) + " s)");
      }
    }
    if (std::optional<Item> ns = find(*controller, "null_space")) out.controller.null_space = boolean(*ns) ? 1 : 0;
    if (std::optional<Item> k = find(*controller, "null_stiffness")) {
      out.controller.null_stiffness = number(*k);
      if (out.controller.null_stiffness < 0.0) fail(*k, "must be >= 0 N m/rad, got " + number_text(out.controller.null_stiffness));
    }
    if (std::optional<Item> b = find(*controller, "null_damping")) {
      out.controller.null_damping = number(*b);
      if (out.controller.null_damping < 0.0) fail(*b, "must be >= 0 N m s/rad, got " + number_text(out.controller.null_damping));
    }
  }
  if (std::optional<Item> tolerance = find(item, "motion_tolerance")) {
    expect_map(*tolerance, "a map such as {position: 0.01, orientation: 2} (m, and the file's angle unit)");
    check_keys(*tolerance, {"position", "orientation"});
    if (std::optional<Item> p = find(*tolerance, "position")) out.motion_tolerance.position = positive(*p, "m");
    if (std::optional<Item> o = find(*tolerance, "orientation")) {
      out.motion_tolerance.orientation = positive(*o, angle_name_) * angle_factor_;
    }
  }
  s.simulation = out;
}

Scenario Parser::parse(const std::string& yaml_text) {
  const auto malformed = [this](const YAML::Mark& mark, const std::string& what) {
    std::string problem = "malformed YAML: " + what;
    if (mark.column >= 0) problem += " (column " + std::to_string(mark.column + 1) + ")";
    fail(mark.line >= 0 ? mark.line + 1 : 0, "", problem);
  };
  DocumentCount count;
  YAML::Node document;
  try {
    count = count_documents(yaml_text);
    if (count.stuck) {
      const auto at = static_cast<std::size_t>(count.stuck_at.pos);
      malformed(count.stuck_at,
                at < yaml_text.size() ? "unexpected " + in_quotes(yaml_text.substr(at, 1)) : "unexpected text");
    }
    if (count.documents > 1) {
      fail(count.second_line, "", "the file holds " + std::to_string(count.documents) +
                                      " YAML documents (---); a scenario is exactly one");
    }
    if (count.documents == 1) document = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    malformed(e.mark, e.msg);
  }
  Item root;
  root.node = document;
  root.line = root.key_line = 0;
  const std::vector<std::string> top = {"robot",  "angle_unit", "q",          "task",   "manipulator",
                                        "human",  "faults",     "strategies", "prefer", "gravity",
                                        "on_unreachable", "tie_tolerance", "simulation"};
  if (count.documents == 0 || root.node.IsNull()) {
    fail(0, "", "the scenario is empty; it needs the keys robot, angle_unit, q, manipulator, human, faults");
  }
  root.line = root.key_line = mark_line(root.node);
  if (!root.node.IsMap()) fail(root.line, "", "expected a map of keys (robot, q, ...) at the top, got " + describe(root.node));
  root.line = root.key_line = 0;  // missing top-level keys have no line
  check_keys(root, top);

  const Item robot_item = require(root, "robot", "a built-in name such as puma560, an inline DH table or {urdf: PATH}");
  const Item q_item = require(root, "q", "the joint positions before the fault, one per joint");
  const Item manipulator_item = require(root, "manipulator", "force: [...] or torque: [...]");
  const Item human_item = require(root, "human", "force: [...] and limit: [...]");
  const Item faults_item = require(root, "faults", "a list of locked-joint sets such as [[2]], or all");
  const AngleUnit unit = parse_angle_unit(root);

  parse_robot(robot_item);
  Chain& chain = *chain_;
  JointVector q = parse_q(q_item, chain);
  ForceTask task = parse_task(find(root, "task"), chain);

  Scenario s{.source = source_,
             .robot = robot_,
             .chain = chain,
             .angle_unit = unit,
             .task = std::move(task),
             .state = {},
             .options = {},
             .faults = {},
             .all_single_faults = false,
             .faults_up_to = 0,
             .strategies = {},
             .warnings = {},
             .unreachable_is_error = false,
             .manipulator_force_line = 0,
             .largest = {},
             .simulation = {}};
  s.state.q = q;
  parse_manipulator(manipulator_item, s);
  parse_human(human_item, s);
  parse_faults(faults_item, s);

  if (std::optional<Item> strategies = find(root, "strategies")) {
    const std::vector<Item> items = list(*strategies, "a list of strategies (robot_first, human_first, optimal)");
    if (items.empty()) fail(*strategies, "the list is empty: name at least one of robot_first, human_first, optimal");
    for (const Item& element : items) {
      const std::string name = word(element, "strategy", {"robot_first", "human_first", "optimal"});
      const Strategy strategy = *strategy_from_string(name.c_str());
      if (std::find(s.strategies.begin(), s.strategies.end(), strategy) != s.strategies.end()) {
        fail(element, "strategy " + in_quotes(name) + " is named twice");
      }
      s.strategies.push_back(strategy);
    }
  } else {
    s.strategies = {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal};
  }

  if (std::optional<Item> prefer = find(root, "prefer")) {
    s.options.prefer = word(*prefer, "prefer value", {"robot", "human"}) == "robot" ? Prefer::Robot : Prefer::Human;
    if (std::find(s.strategies.begin(), s.strategies.end(), Strategy::Optimal) == s.strategies.end()) {
      s.warnings.push_back("prefer: has no effect: it only steers the optimal strategy, which strategies does not list");
    }
  }
  if (std::optional<Item> tie = find(root, "tie_tolerance")) {
    s.options.tie_tolerance = number(*tie);
    if (!(s.options.tie_tolerance >= 0.0)) fail(*tie, "must be >= 0 (0: exact ties only), got " + number_text(s.options.tie_tolerance));
  }
  if (std::optional<Item> gravity = find(root, "gravity")) {
    s.options.gravity = boolean(*gravity);
    if (s.options.gravity && !chain.has_inertials()) {
      fail(*gravity, "true needs the link masses, and robot " + in_quotes(chain.name()) +
                         " has none (give every inline joint a mass, or write gravity: false)");
    }
  } else {
    s.options.gravity = chain.has_inertials();
  }
  if (std::optional<Item> unreachable = find(root, "on_unreachable")) {
    s.unreachable_is_error = word(*unreachable, "on_unreachable value", {"warn", "error"}) == "error";
  }
  if (std::optional<Item> force = find(manipulator_item, "force")) s.manipulator_force_line = force->line;
  if (std::optional<Item> simulation = find(root, "simulation")) parse_simulation(*simulation, s);
  s.largest = largest_;
  s.warnings.insert(s.warnings.begin(), warnings_.begin(), warnings_.end());
  return s;
}

}  // namespace

ScenarioError::ScenarioError(std::string source, int line, std::string key, std::string problem)
    : std::runtime_error(format_message(source, line, key, problem)),
      source_(std::move(source)),
      line_(line),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

const char* to_string(AngleUnit unit) noexcept { return unit == AngleUnit::Degree ? "deg" : "rad"; }

Scenario load_scenario_string(const std::string& yaml, const std::string& source_name, const std::string& base_dir) {
  Parser parser(source_name, base_dir);
  return parser.parse(yaml);
}

Scenario load_scenario_file(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path);
  } catch (const std::exception& e) {  // InputError, or a bad FTFORCE_MAX_INPUT_BYTES
    const std::string problem = e.what();
    throw ScenarioError(path, 0, "", "cannot read the scenario: " + (problem == "is a directory" ? "it is a directory" : problem));
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return load_scenario_string(text, path, parent.empty() ? std::string(".") : parent.string());
}

}  // namespace ftforce
