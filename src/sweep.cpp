// sweep.cpp — a sweep's poses and rows (see sweep.hpp). Moved here from the CLI so that
// `ftforce sweep`, `ftforce.sweep` and the Dask chunks read the same options the same way and
// write the same bytes.
#include "ftforce/sweep.hpp"

#include "ftforce/cartesian.hpp"
#include "ftforce/input.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/number.hpp"
#include "ftforce/report.hpp"
#include "ftforce/solver.hpp"

#include "csv_fields.hpp"
#include "text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace ftforce::sweep {
namespace {

[[noreturn]] void bad(const std::string& message) { throw std::invalid_argument(message); }

using detail::split_fields;
using detail::trim_field;
using detail::finite_field;

// A whole number in [lo, hi] (up to 2^64 - 1, beyond a double's exact integers: its own reader).
std::uint64_t parse_whole(const std::string& raw, const std::string& where, std::uint64_t lo, std::uint64_t hi) {
  const std::string token = trim_field(raw);
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || ec != std::errc() || ptr != token.data() + token.size() || value < lo || value > hi) {
    bad(where + " " + detail::in_quotes(token) + " is not a whole number in " + std::to_string(lo) + ".." +
        std::to_string(hi));
  }
  return value;
}

double unit_factor(const Scenario& s, int joint) {
  return s.angle_unit == AngleUnit::Degree && s.chain.joint(joint).type == JointType::Revolute
             ? std::numbers::pi / 180.0
             : 1.0;
}

// "q3". Built by append: GCC 12 warns (-Wrestrict, a false positive) on "q" + std::to_string(j).
std::string q_name(int joint) {
  std::string name = "q";
  name += std::to_string(joint);
  return name;
}

std::string unit_name(const Scenario& s, int joint) {
  return s.chain.joint(joint).type == JointType::Revolute ? to_string(s.angle_unit) : "m";
}

// True when `value` (in the scenario's unit) lies outside joint `joint`'s limits.
bool outside_limits(const Scenario& s, int joint, double value) {
  const Joint& j = s.chain.joint(joint);
  const double q = value * unit_factor(s, joint);
  return q < j.q_min || q > j.q_max;
}

// "[-160, 160] deg": joint `joint`'s limits in the scenario's unit.
std::string limits_text(const Scenario& s, int joint) {
  const Joint& j = s.chain.joint(joint);
  const double factor = unit_factor(s, joint);
  return "[" + report::exact_number(j.q_min / factor) + ", " + report::exact_number(j.q_max / factor) + "] " +
         unit_name(s, joint);
}

// A path CSV whose header (its first line with text) starts with [t,]x: Cartesian rows.
bool cartesian_header(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (trim_field(line).empty()) continue;
    const std::vector<std::string> cells = split_fields(line, ',');
    const std::size_t first = !cells.empty() && trim_field(cells[0]) == "t" ? 1 : 0;
    return cells.size() > first && trim_field(cells[first]) == "x";
  }
  return false;
}

// The scenario's IK for Cartesian poses: a count of attempts, not a time, so that the rows
// are the same on every machine (IkOptions: time_budget 0 is reproducible bit for bit).
IkOptions cartesian_ik_options() {
  IkOptions options;
  options.mode = IkMode::Pose;
  options.time_budget = 0.0;
  options.max_attempts = 32;
  return options;
}

// More Cartesian grid poses than this are refused: each is solved when the plan is made.
constexpr std::uint64_t kMaxCartesianGrid = 1000000;

}  // namespace

void check_spec(const PoseSpec& spec) {
  const bool has_path = !spec.path.empty() || spec.has_path_text;
  const int given = (spec.grid.empty() ? 0 : 1) + (spec.samples.empty() ? 0 : 1) + (has_path ? 1 : 0) +
                    (spec.cartesian_grid.empty() ? 0 : 1);
  if (given != 1) bad("give exactly one of --grid, --samples, --path, --cartesian-grid");
  if (!spec.seed.empty() && spec.samples.empty()) bad("--seed needs --samples");
  if (!spec.max_step.empty() && !has_path) bad("--max-step needs a Cartesian --path (x,y,z columns)");
}

std::vector<analysis::GridAxis> parse_grid(const std::string& text, const Chain& chain) {
  std::vector<analysis::GridAxis> axes;
  const std::vector<std::string> entries = split_fields(text, ',');
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const std::string where = "--grid entry " + std::to_string(e + 1);
    const std::vector<std::string> fields = split_fields(trim_field(entries[e]), ':');
    if (fields.size() != 4) bad(where + " " + detail::in_quotes(trim_field(entries[e])) + " is not J:FROM:TO:COUNT");
    analysis::GridAxis axis;
    axis.joint = static_cast<int>(parse_whole(fields[0], where + " joint", 1, static_cast<std::uint64_t>(chain.dof()))) - 1;
    axis.from = finite_field(fields[1], where + " FROM");
    axis.to = finite_field(fields[2], where + " TO");
    axis.count = static_cast<int>(parse_whole(fields[3], where + " COUNT", 1, 1000000000));
    axes.push_back(axis);
  }
  try {
    (void)analysis::grid_size(chain, axes);
  } catch (const std::invalid_argument& e) {
    bad(std::string("--grid: ") + e.what());
  }
  return axes;
}

PathRows parse_path(std::istream& in, const std::string& name, int dof) {
  PathRows rows;
  const std::string shown = detail::printable(detail::shortened(name));
  std::string line;
  int line_number = 0;
  bool header = false;
  std::size_t width = 0;
  while (std::getline(in, line)) {
    ++line_number;
    // A UTF-8 byte order mark (what some spreadsheets write first) is not part of the header.
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::string where = "--path " + shown + ":" + std::to_string(line_number);
    if (trim_field(line).empty()) continue;
    const std::vector<std::string> cells = split_fields(line, ',');
    if (!header) {
      std::vector<std::string> names;
      for (const std::string& c : cells) names.push_back(trim_field(c));
      rows.has_t = !names.empty() && names[0] == "t";
      std::vector<std::string> expected;
      if (rows.has_t) expected.emplace_back("t");
      for (int j = 1; j <= dof; ++j) expected.push_back(q_name(j));
      std::string expected_text;
      for (std::size_t i = 0; i < expected.size(); ++i) expected_text += (i ? "," : "") + expected[i];
      const std::string rule = "the header must be '" + expected_text + "' (optionally with a first column t)";
      std::unordered_map<std::string, std::size_t> seen;  // a hash: a header of a million columns too
      for (std::size_t i = 0; i < names.size(); ++i) {
        const auto [at, added] = seen.emplace(names[i], i);
        if (!added) {
          bad(where + ": column " + std::to_string(i + 1) + " " + detail::in_quotes(names[i]) + " repeats column " +
              std::to_string(at->second + 1) + "; " + rule);
        }
      }
      for (std::size_t i = 0; i < std::max(names.size(), expected.size()); ++i) {
        if (i >= names.size()) {
          bad(where + ": " + rule + ", got " + std::to_string(names.size()) + " columns (no '" + expected[i] + "')");
        }
        if (i >= expected.size()) {
          bad(where + ": " + rule + ", got " + std::to_string(names.size()) + " columns (column " +
              std::to_string(i + 1) + " is " + detail::in_quotes(names[i]) + ")");
        }
        if (names[i] != expected[i]) {
          bad(where + ": " + rule + "; column " + std::to_string(i + 1) + " is " + detail::in_quotes(names[i]) +
              ", expected '" + expected[i] + "'");
        }
      }
      width = names.size();
      header = true;
      continue;
    }
    if (cells.size() != width) {
      bad(where + ": " + std::to_string(cells.size()) + " values, the header has " + std::to_string(width));
    }
    std::vector<double> q;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string column = rows.has_t && i == 0 ? "t" : q_name(static_cast<int>(i) + (rows.has_t ? 0 : 1));
      const double v = finite_field(cells[i], where + ": " + column);
      if (rows.has_t && i == 0) {
        rows.t.push_back(v);
      } else {
        q.push_back(v);
      }
    }
    rows.q.push_back(std::move(q));
    rows.lines.push_back(line_number);
  }
  if (in.bad()) bad("--path " + shown + ": read error");
  if (!header) bad("--path " + shown + ": the file is empty (it needs a header q1,...,q" + std::to_string(dof) + ")");
  if (rows.q.empty()) bad("--path " + shown + ": no poses after the header");
  return rows;
}

PathRows read_path(const std::string& file, int dof) {
  std::string text;
  try {
    text = read_input_file(file);  // the one input cap (ftforce/input.hpp), FIFOs and devices too
  } catch (const std::exception& e) {  // InputError, or a bad FTFORCE_MAX_INPUT_BYTES
    bad("--path " + detail::in_quotes(file) + ": cannot read the file: " + e.what());
  }
  std::istringstream in(std::move(text));
  return parse_path(in, file, dof);
}

// ---- the plan ----------------------------------------------------------------------------------

Plan::Plan(const Scenario& scenario, const PoseSpec& spec, bool per_fault)
    : scenario_(&scenario), per_fault_(per_fault) {
  check_spec(spec);
  if (scenario.state.manipulator_force.size() == 0) {
    bad(scenario.source + ": manipulator.torque: a sweep needs manipulator.force (the torques are J_task^T F at each pose)");
  }
  const Chain& chain = scenario.chain;
  const int n = chain.dof();
  factor_.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) factor_[static_cast<std::size_t>(j)] = unit_factor(scenario, j);
  if (!spec.grid.empty()) {
    kind_ = Kind::Grid;
    axes_ = parse_grid(spec.grid, chain);
    count_ = analysis::grid_size(chain, axes_);
  } else if (!spec.samples.empty()) {
    kind_ = Kind::Samples;
    count_ = parse_whole(spec.samples, "--samples", 1, std::uint64_t{1} << 40);
    if (!spec.seed.empty()) seed_ = parse_whole(spec.seed, "--seed", 0, UINT64_MAX);
    try {
      analysis::sample_ranges(chain, lo_, hi_);
    } catch (const std::invalid_argument& e) {
      bad(std::string("--samples: ") + e.what());
    }
  } else if (!spec.cartesian_grid.empty()) {
    kind_ = Kind::Path;  // poses by index, as a path's
    cartesian_ = true;
    std::uint64_t total = 1;
    std::vector<int> seen;
    const std::vector<std::string> entries = split_fields(spec.cartesian_grid, ',');
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const std::string where = "--cartesian-grid entry " + std::to_string(e + 1);
      const std::vector<std::string> fields = split_fields(trim_field(entries[e]), ':');
      if (fields.size() != 4) bad(where + " " + detail::in_quotes(trim_field(entries[e])) + " is not AXIS:FROM:TO:COUNT (AXIS x, y or z)");
      const std::string name = trim_field(fields[0]);
      if (name != "x" && name != "y" && name != "z") bad(where + ": the axis " + detail::in_quotes(name) + " is not x, y or z");
      analysis::GridAxis axis;
      axis.joint = name[0] - 'x';
      if (std::find(seen.begin(), seen.end(), axis.joint) != seen.end()) bad(where + ": the axis " + name + " is given twice");
      seen.push_back(axis.joint);
      axis.from = finite_field(fields[1], where + " FROM");
      axis.to = finite_field(fields[2], where + " TO");
      axis.count = static_cast<int>(parse_whole(fields[3], where + " COUNT", 1, kMaxCartesianGrid));
      total *= static_cast<std::uint64_t>(axis.count);
      if (total > kMaxCartesianGrid) {
        bad("--cartesian-grid: more than " + std::to_string(kMaxCartesianGrid) +
            " poses (each is solved by inverse kinematics before the sweep)");
      }
      axes_.push_back(axis);
    }
    count_ = total;
    const Transform here = tool_pose(chain, scenario.state.q);
    for (std::size_t index = 0; index < count_; ++index) {
      Eigen::Vector3d p = here.translation();
      for (std::size_t a = 0; a < axes_.size(); ++a) p[axes_[a].joint] = analysis::grid_value(axes_, a, index);
      cartesian_values_.push_back({p[0], p[1], p[2], 0, 0, 0, 1});
    }
  } else {
    kind_ = Kind::Path;
    std::string text;
    if (spec.has_path_text) {
      text = spec.path_text;
    } else {
      try {
        text = read_input_file(spec.path);  // the one input cap (ftforce/input.hpp), FIFOs and devices too
      } catch (const std::exception& e) {  // InputError, or a bad FTFORCE_MAX_INPUT_BYTES
        bad("--path " + detail::in_quotes(spec.path) + ": cannot read the file: " + e.what());
      }
    }
    // A UTF-8 byte order mark before the header is skipped, for Cartesian rows as for q rows.
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
    std::istringstream in(text);
    if (cartesian_header(text)) {
      cartesian_ = cartesian_path_ = true;
      cartesian::PoseRows rows;
      try {
        rows = cartesian::parse_pose_csv(in, spec.path, {.allow_t = true, .orientation_required = false, .orientation_allowed = true});
      } catch (const std::invalid_argument& e) {
        bad(std::string("--path ") + e.what());
      }
      path_.has_t = rows.has_t;
      path_.t = std::move(rows.t);
      cartesian_orientation_ = rows.has_orientation;
      cartesian_values_ = std::move(rows.values);
      count_ = cartesian_values_.size();
    } else {
      path_ = parse_path(in, spec.path, n);
      count_ = path_.q.size();
    }
  }
  if (kind_ == Kind::Grid) {
    for (std::size_t a = 0; a < axes_.size(); ++a) {
      const analysis::GridAxis& axis = axes_[a];
      if (outside_limits(scenario, axis.joint, axis.from) || outside_limits(scenario, axis.joint, axis.to)) {
        warnings_.push_back("--grid entry " + std::to_string(a + 1) + ": joint " + std::to_string(axis.joint + 1) +
                            " from " + report::exact_number(axis.from) + " to " + report::exact_number(axis.to) + " " +
                            unit_name(scenario, axis.joint) + " leaves its range " +
                            limits_text(scenario, axis.joint) + "; those poses are solved as given");
      }
    }
  } else if (kind_ == Kind::Path) {
    std::size_t outside = 0;
    std::string first;
    for (std::size_t i = 0; i < path_.q.size(); ++i) {
      for (int j = 0; j < n; ++j) {
        const double value = path_.q[i][static_cast<std::size_t>(j)];
        if (!outside_limits(scenario, j, value)) continue;
        if (outside++ == 0) {
          first = "line " + std::to_string(path_.lines[i]) + ": q" + std::to_string(j + 1) + " = " +
                  report::exact_number(value) + " " + unit_name(scenario, j) + " outside " + limits_text(scenario, j);
        }
        break;
      }
    }
    if (outside > 0) {
      warnings_.push_back("--path " + detail::printable(detail::shortened(spec.path)) + ": " +
                          std::to_string(outside) + " of " + std::to_string(path_.q.size()) +
                          (path_.q.size() == 1 ? " pose leaves" : " poses leave") +
                          " the joint limits (first: " + first + "); they are solved as given");
    }
  }
  {
    // The Solver's own checks (std::invalid_argument naming the field) before any output.
    const Solver check(scenario.chain, scenario.task, scenario.options);
  }
  if (cartesian_) solve_cartesian(spec.max_step);

  const auto add = [&](std::string name, bool text) {
    columns_.push_back(std::move(name));
    text_.push_back(text ? 1 : 0);
  };
  add("pose", false);
  if (path_.has_t) add("t", false);
  if (cartesian_) {
    for (const char* name : {"x", "y", "z"}) add(name, false);
    if (cartesian_orientation_) {
      for (const char* name : {"qx", "qy", "qz", "qw"}) add(name, false);
    }
  }
  for (int j = 1; j <= n; ++j) add("q" + std::to_string(j), false);
  if (cartesian_path_) {
    add("joint_step", false);
    add("over_max_step", false);
  }
  if (per_fault_) {
    add("locked", true);
    add("jump_at_fault_norm", false);
    for (Strategy s : scenario.strategies) {
      add(std::string(to_string(s)) + "_final_jump_norm", false);
      add(std::string(to_string(s)) + "_status", true);
    }
  } else {
    add("rank", false);
    add("status", true);
    add("fault_sets", false);
    add("worst_jump_at_fault", false);
    add("worst_jump_at_fault_locked", true);
    for (Strategy s : scenario.strategies) {
      const std::string name(to_string(s));
      add(name + "_worst_final_jump", false);
      add(name + "_worst_locked", true);
      add(name + "_recoverable", false);
      add(name + "_over_torque_limit", false);
      add(name + "_failed", false);
    }
  }
}

namespace {

// A joint the grid does not move, in the file's unit as the file wrote it: -15 deg, not the
// radians divided back (-14.999999999999998). Rounded to 15 significant digits only when the
// rounded value is the same pose (times `factor` it is `q` again), so the row reruns as printed.
double as_in_file(double q, double factor) {
  const double shown = q * (1.0 / factor);
  char text[40];
  const std::to_chars_result written = std::to_chars(text, text + sizeof text, shown, std::chars_format::general, 15);
  if (written.ec != std::errc()) return shown;
  double rounded = shown;
  const std::from_chars_result read = std::from_chars(text, written.ptr, rounded);
  if (read.ec != std::errc() || read.ptr != written.ptr) return shown;
  return rounded * factor == q ? rounded : shown;
}

}  // namespace

void Plan::fill(std::size_t index, JointVector& q, JointVector& q_out) const {
  const Scenario& s = *scenario_;
  const int n = s.chain.dof();
  q_out.resize(n);
  switch (kind_) {
    case Kind::Grid:
      q = s.state.q;
      for (int j = 0; j < n; ++j) q_out[j] = as_in_file(q[j], factor_[static_cast<std::size_t>(j)]);
      for (std::size_t a = 0; a < axes_.size(); ++a) {
        const int j = axes_[a].joint;
        q_out[j] = analysis::grid_value(axes_, a, index);
        q[j] = q_out[j] * factor_[static_cast<std::size_t>(j)];
      }
      return;
    case Kind::Samples:
      q = analysis::sample_pose(lo_, hi_, seed_, index);
      for (int j = 0; j < n; ++j) q_out[j] = q[j] * (1.0 / factor_[static_cast<std::size_t>(j)]);
      return;
    case Kind::Path:
      if (cartesian_) {
        q = ik_q_[index];
        for (int j = 0; j < n; ++j) q_out[j] = q[j] * (1.0 / factor_[static_cast<std::size_t>(j)]);
        return;
      }
      q.resize(n);
      for (int j = 0; j < n; ++j) {
        q_out[j] = path_.q[index][static_cast<std::size_t>(j)];
        q[j] = q_out[j] * factor_[static_cast<std::size_t>(j)];
      }
      return;
  }
}

void Plan::solve_cartesian(const std::string& max_step) {
  const Scenario& s = *scenario_;
  const Chain& chain = s.chain;
  const int n = chain.dof();
  const double unit = s.angle_unit == AngleUnit::Degree ? std::numbers::pi / 180.0 : 1.0;
  max_step_ = max_step.empty() ? 10.0 * std::numbers::pi / 180.0 / unit : finite_field(max_step, "--max-step");
  if (!(max_step_ > 0.0)) bad("--max-step " + detail::in_quotes(trim_field(max_step)) + " must be > 0");
  // Absent orientation columns: the scenario's TCP orientation (of its q, or of its pose).
  const Eigen::Quaterniond scenario_orientation(tool_pose(chain, s.state.q).linear());
  std::vector<Transform> targets;
  targets.reserve(count_);
  for (const std::array<double, 7>& v : cartesian_values_) {
    const Eigen::Quaterniond orientation =
        cartesian_orientation_ ? Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized() : scenario_orientation;
    targets.push_back(cartesian::pose(Eigen::Vector3d(v[0], v[1], v[2]), orientation));
  }
  std::vector<IkResult> answers;
  if (cartesian_path_) {
    // One after the other, each seeded by the last answer that reached: a continuous path.
    IkSolver ik(chain, cartesian_ik_options());
    Eigen::VectorXd seed = s.state.q;
    answers.resize(count_);
    for (std::size_t i = 0; i < count_; ++i) {
      ik.solve(targets[i], seed, answers[i]);
      if (answers[i].status == IkStatus::Ok) seed = answers[i].q;
    }
  } else {
    answers = cartesian::solve_all(chain, cartesian_ik_options(), targets, {Eigen::VectorXd(s.state.q)});
  }
  ik_q_.resize(count_);
  reached_.assign(count_, 0);
  step_.assign(count_, std::numeric_limits<double>::quiet_NaN());
  const JointVector* previous = nullptr;
  for (std::size_t i = 0; i < count_; ++i) {
    ik_q_[i] = answers[i].q;
    reached_[i] = answers[i].status == IkStatus::Ok ? 1 : 0;
    if (reached_[i] == 0) continue;
    if (previous != nullptr) {
      double step = 0.0;
      for (int j = 0; j < n; ++j) {
        if (chain.joint(j).type == JointType::Revolute) step = std::max(step, std::abs(ik_q_[i][j] - (*previous)[j]) / unit);
      }
      step_[i] = step;
    }
    previous = &ik_q_[i];
  }
}

std::size_t Plan::run(std::size_t begin, std::size_t end,
                      const std::function<void(const analysis::PoseOutcome&, std::size_t index)>& sink,
                      const analysis::SweepOptions& options) const {
  end = std::min(end, count_);
  begin = std::min(begin, end);
  analysis::PoseSource poses;
  poses.count = end - begin;
  poses.fill = [this, begin](std::size_t index, JointVector& q, JointVector& q_out) { fill(begin + index, q, q_out); };
  return analysis::sweep(
      *scenario_, scenario_->faults, poses,
      [&](const analysis::PoseOutcome& p) { sink(p, begin + p.index); }, options);
}

// ---- rows --------------------------------------------------------------------------------------

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// One row's cells, rendered as they are added.
class Cells {
 public:
  Cells(std::string& out, bool json) : out_(out), json_(json) {}
  void empty() { sep(); out_ += json_ ? "null" : ""; }
  void number(double v) {
    sep();
    out_ += json_ && !std::isfinite(v) ? std::string("null") : report::exact_number(v);
  }
  void whole(long long v) { sep(); out_ += std::to_string(v); }
  void text(const std::string& v) { sep(); out_ += json_ ? quoted(v) : v; }

 private:
  void sep() {
    if (count_++ > 0) out_ += json_ ? ", " : ",";
  }
  std::string& out_;
  bool json_;
  std::size_t count_ = 0;
};

}  // namespace

RowWriter::RowWriter(const Plan& plan, Format format) : plan_(plan), json_(format == Format::Json) {}

std::string RowWriter::begin() const {
  const std::vector<std::string>& columns = plan_.columns();
  std::string text;
  if (json_) {
    text = "{\"columns\": [";
    for (std::size_t i = 0; i < columns.size(); ++i) text += (i ? ", " : "") + quoted(columns[i]);
    text += "], \"rows\": [";
  } else {
    for (std::size_t i = 0; i < columns.size(); ++i) text += (i ? "," : "") + columns[i];
    text += "\n";
  }
  return text;
}

std::string RowWriter::end() const {
  if (!json_) return {};
  return rows_ ? "\n]}\n" : "]}\n";
}

std::vector<std::string> RowWriter::warnings() const {
  std::vector<std::string> out;
  if (unreachable_ik_ > 0) {
    out.push_back(std::to_string(unreachable_ik_) + " of " + std::to_string(poses_) +
                  " Cartesian poses not reached by inverse kinematics within the joint limits; their rows have the "
                  "status unreachable");
  }
  if (unreachable_ == 0) return out;
  const std::string count = std::to_string(unreachable_) + " of " + std::to_string(poses_) + " poses";
  const std::string first = "(the first: pose " + std::to_string(first_unreachable_) + ")";
  if (unreachable_is_error_) {
    out.push_back("manipulator.force: the arm cannot make this force at " + count + " " + first +
            "; their rows have the status force_unreachable and no answers (on_unreachable: error)");
    return out;
  }
  out.push_back("manipulator.force: the arm cannot make this force at " + count + " " + first +
          "; their answers are for the part it makes (on_unreachable: error gives them the status "
          "force_unreachable)");
  return out;
}

void RowWriter::append(const analysis::PoseOutcome& p, std::size_t index, std::string& out) {
  ++poses_;
  if (plan_.unreachable(index)) {
    ++unreachable_ik_;
  } else if (p.force_unreachable) {
    if (unreachable_++ == 0) first_unreachable_ = index;
    unreachable_is_error_ = p.status == Status::ForceUnreachable;
  }
  const Scenario& scenario = plan_.scenario();
  const std::vector<FaultSet>& faults = scenario.faults;
  const std::vector<Strategy>& strategies = scenario.strategies;
  const std::size_t ns = strategies.size();
  const int n = scenario.chain.dof();
  const auto open = [&] {
    if (json_) out += rows_ ? ",\n  [" : "\n  [";
    ++rows_;
  };
  const auto close = [&] { out += json_ ? "]" : "\n"; };
  const bool unreachable = plan_.unreachable(index);
  const auto lead = [&](Cells& cells) {
    cells.whole(static_cast<long long>(index));
    if (plan_.has_t()) cells.number(plan_.path_t(index));
    if (plan_.cartesian_) {
      const std::array<double, 7>& v = plan_.cartesian_values_[index];
      for (std::size_t k = 0; k < (plan_.cartesian_orientation_ ? 7u : 3u); ++k) cells.number(v[k]);
    }
    for (int j = 0; j < n; ++j) cells.number(p.q_out[j]);
    if (plan_.cartesian_path_) {
      const double step = plan_.step_[index];
      if (std::isnan(step)) {
        cells.empty();
        cells.empty();
      } else {
        cells.number(step);
        cells.whole(step > plan_.max_step_ ? 1 : 0);
      }
    }
  };
  if (unreachable) {
    // Inverse kinematics found no q for this pose: a row that says so, with no answers.
    const std::size_t rows = plan_.per_fault() ? faults.size() : 1;
    for (std::size_t f = 0; f < rows; ++f) {
      open();
      Cells cells(out, json_);
      lead(cells);
      const std::size_t first = plan_.columns().size() - (plan_.per_fault() ? 2 + 2 * ns : 5 + 5 * ns);
      for (std::size_t c = first; c < plan_.columns().size(); ++c) {
        const std::string& name = plan_.columns()[c];
        const bool status = name == "status" || (name.size() > 7 && name.compare(name.size() - 7, 7, "_status") == 0);
        if (name == "locked") {
          cells.text(report::locked_label(faults[f]));
        } else if (status) {
          cells.text("unreachable");
        } else {
          cells.empty();
        }
      }
      close();
    }
    return;
  }
  const bool ok = p.status >= Status::Ok;
  if (plan_.per_fault()) {
    for (std::size_t f = 0; f < faults.size(); ++f) {
      open();
      Cells cells(out, json_);
      lead(cells);
      cells.text(report::locked_label(faults[f]));
      if (ok && p.statuses[f * ns] != Status::InvalidInput) {
        cells.number(p.jump_at_fault_norm[f]);
      } else {
        cells.empty();
      }
      for (std::size_t s = 0; s < ns; ++s) {
        const Status status = p.statuses[f * ns + s];
        if (status >= Status::Ok) {
          cells.number(p.final_jump_norm[f * ns + s]);
        } else {
          cells.empty();
        }
        cells.text(std::string(to_string(status)));
      }
      close();
    }
    return;
  }
  open();
  Cells cells(out, json_);
  lead(cells);
  const report::FaultSummary summary = analysis::summarise(p, faults, strategies);
  if (ok) {
    cells.whole(p.rank);
  } else {
    cells.empty();
  }
  cells.text(std::string(to_string(p.status)));
  cells.whole(summary.fault_sets);
  if (summary.has_worst_jump) {
    cells.number(summary.worst_jump_at_fault);
    cells.text(report::locked_label(summary.worst_jump_locked));
  } else {
    cells.empty();
    cells.empty();
  }
  for (const report::StrategySummary& k : summary.strategies) {
    if (k.has_worst) {
      cells.number(k.worst_final_jump);
      cells.text(report::locked_label(k.worst));
    } else {
      cells.empty();
      cells.empty();
    }
    cells.whole(k.recoverable);
    cells.whole(k.over_torque_limit);
    cells.whole(k.failed);
  }
  close();
}

std::string run_text(const Plan& plan, std::size_t begin, std::size_t end, Format format,
                     const analysis::SweepOptions& options, std::vector<std::string>* warnings) {
  RowWriter writer(plan, format);
  std::string text = writer.begin();
  (void)plan.run(begin, end, [&](const analysis::PoseOutcome& p, std::size_t index) { writer.append(p, index, text); },
                 options);
  text += writer.end();
  if (warnings != nullptr) *warnings = writer.warnings();
  return text;
}

}  // namespace ftforce::sweep
