// apps/ftforce/cmd_sweep.cpp — `ftforce sweep SCENARIO.yaml (--grid J:FROM:TO:COUNT[,...] |
// --samples N [--seed S] | --path FILE.csv) [--per-fault] [--format csv|json] [--output PATH]
// [--threads T] [--progress]`: the scenario's fault table at many poses (docs/analysis.md).
//
// A thin layer over analysis::sweep: it parses the poses, writes the rows as they come (in
// pose order, whatever T), shows a progress bar on stderr when stderr is a terminal or with
// --progress, and stops on Ctrl-C within a pose per thread: exit 130, no --output file, the
// number of poses done on stderr. A pose without an answer is a row with its status (exit 0).
// Bad input: one line on stderr, nothing on stdout, no file, exit 2 (main's contract).
#include "cli_analysis.hpp"
#include "cli_common.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"

#include <unistd.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace ftforce::cli {
namespace {

struct SweepCliOptions {
  std::string scenario;
  std::string grid;
  std::string samples;
  std::string seed;
  std::string path;
  bool per_fault = false;
  std::string format = "csv";
  std::string output;
  int threads = 0;
  bool progress = false;
};

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_sigint(int) { g_interrupted.store(true, std::memory_order_relaxed); }

// SIGINT sets g_interrupted while this lives; the previous handler comes back after.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = on_sigint;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptGuard() { sigaction(SIGINT, &previous_, nullptr); }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previous_ {};
};

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

// A finite number, or UsageError "<where> '<token>' is not a number".
double parse_number(const std::string& raw, const std::string& where) {
  const std::string token = trim(raw);
  const char* begin = token.data() + (!token.empty() && token[0] == '+' ? 1 : 0);
  const char* end = token.data() + token.size();
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (token.empty()) throw UsageError(where + " is empty");
  if (ec == std::errc::result_out_of_range) throw UsageError(where + " '" + token + "' is out of range");
  if (ec != std::errc() || ptr != end || begin == end) throw UsageError(where + " '" + token + "' is not a number");
  if (!std::isfinite(value)) throw UsageError(where + " '" + token + "' is not a finite number");
  return value;
}

// A whole number in [lo, hi], or UsageError naming `where`.
std::uint64_t parse_whole(const std::string& raw, const std::string& where, std::uint64_t lo, std::uint64_t hi) {
  const std::string token = trim(raw);
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (token.empty() || ec != std::errc() || ptr != token.data() + token.size() || value < lo || value > hi) {
    throw UsageError(where + " '" + token + "' is not a whole number in " + std::to_string(lo) + ".." +
                     std::to_string(hi));
  }
  return value;
}

double unit_factor(const Scenario& s, int joint) {
  return s.angle_unit == AngleUnit::Degree && s.chain.joint(joint).type == JointType::Revolute
             ? std::numbers::pi / 180.0
             : 1.0;
}

std::vector<analysis::GridAxis> parse_grid(const std::string& text, const Chain& chain) {
  std::vector<analysis::GridAxis> axes;
  const std::vector<std::string> entries = split(text, ',');
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const std::string where = "--grid entry " + std::to_string(e + 1);
    const std::vector<std::string> fields = split(trim(entries[e]), ':');
    if (fields.size() != 4) {
      throw UsageError(where + " '" + trim(entries[e]) + "' is not J:FROM:TO:COUNT");
    }
    analysis::GridAxis axis;
    axis.joint = static_cast<int>(parse_whole(fields[0], where + " joint", 1, static_cast<std::uint64_t>(chain.dof()))) - 1;
    axis.from = parse_number(fields[1], where + " FROM");
    axis.to = parse_number(fields[2], where + " TO");
    axis.count = static_cast<int>(parse_whole(fields[3], where + " COUNT", 1, 1000000000));
    axes.push_back(axis);
  }
  try {
    (void)analysis::grid_size(chain, axes);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--grid: ") + e.what());
  }
  return axes;
}

struct PathRows {
  bool has_t = false;
  std::vector<double> t;
  std::vector<std::vector<double>> q;  // file units
};

PathRows read_path(const std::string& file, int dof) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError("--path '" + file + "': cannot read the file");
  PathRows rows;
  std::string line;
  int line_number = 0;
  bool header = false;
  std::size_t width = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = "--path " + file + ":" + std::to_string(line_number);
    if (trim(line).empty()) continue;
    const std::vector<std::string> cells = split(line, ',');
    if (!header) {
      std::vector<std::string> names;
      for (const std::string& c : cells) names.push_back(trim(c));
      rows.has_t = !names.empty() && names[0] == "t";
      std::string expected = rows.has_t ? "t," : "";
      for (int j = 1; j <= dof; ++j) expected += (j > 1 ? ",q" : "q") + std::to_string(j);
      std::string got;
      for (std::size_t i = 0; i < names.size(); ++i) got += (i ? "," : "") + names[i];
      if (got != expected) {
        throw UsageError(where + ": the header must be '" + expected + "' (optionally with a first column t), got '" +
                         got + "'");
      }
      width = names.size();
      header = true;
      continue;
    }
    if (cells.size() != width) {
      throw UsageError(where + ": " + std::to_string(cells.size()) + " values, the header has " +
                       std::to_string(width));
    }
    std::vector<double> q;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string name = rows.has_t && i == 0 ? "t" : "q" + std::to_string(i + (rows.has_t ? 0 : 1));
      const double v = parse_number(cells[i], where + ": " + name);
      if (rows.has_t && i == 0) {
        rows.t.push_back(v);
      } else {
        q.push_back(v);
      }
    }
    rows.q.push_back(std::move(q));
  }
  if (in.bad()) throw UsageError("--path '" + file + "': read error");
  if (!header) throw UsageError("--path " + file + ": the file is empty (it needs a header q1,...,q" + std::to_string(dof) + ")");
  if (rows.q.empty()) throw UsageError("--path " + file + ": no poses after the header");
  return rows;
}

// ---- rows ------------------------------------------------------------------------------------------

// One field: empty (CSV "", JSON null), a number, a whole number or text.
struct Cell {
  enum class Kind { Empty, Number, Whole, Text };
  Kind kind = Kind::Empty;
  double number = 0.0;
  long long whole = 0;
  std::string text;
  Cell() = default;
  Cell(double v) : kind(Kind::Number), number(v) {}       // NOLINT: implicit by design
  Cell(long long v) : kind(Kind::Whole), whole(v) {}      // NOLINT
  Cell(std::string v) : kind(Kind::Text), text(std::move(v)) {}  // NOLINT
};

class RowWriter {
 public:
  RowWriter(OutputFile& out, bool json, std::vector<std::string> columns)
      : out_(out), json_(json), columns_(std::move(columns)) {}
  void begin() {
    std::string text;
    if (json_) {
      text = "{\"columns\": [";
      for (std::size_t i = 0; i < columns_.size(); ++i) text += (i ? ", " : "") + quoted(columns_[i]);
      text += "], \"rows\": [";
    } else {
      for (std::size_t i = 0; i < columns_.size(); ++i) text += (i ? "," : "") + columns_[i];
      text += "\n";
    }
    out_.write(text);
  }
  void row(const std::vector<Cell>& cells) {
    std::string text;
    if (json_) text = std::string(rows_ ? ",\n  [" : "\n  [");
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) text += json_ ? ", " : ",";
      text += render(cells[i]);
    }
    text += json_ ? "]" : "\n";
    ++rows_;
    out_.write(text);
  }
  void end() {
    if (json_) out_.write(rows_ ? "\n]}\n" : "]}\n");
  }

 private:
  static std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    return out + "\"";
  }
  std::string render(const Cell& cell) const {
    switch (cell.kind) {
      case Cell::Kind::Empty: return json_ ? "null" : "";
      case Cell::Kind::Number:
        return json_ && !std::isfinite(cell.number) ? std::string("null") : report::exact_number(cell.number);
      case Cell::Kind::Whole: return std::to_string(cell.whole);
      case Cell::Kind::Text: return json_ ? quoted(cell.text) : cell.text;
    }
    return {};
  }

  OutputFile& out_;
  bool json_;
  std::vector<std::string> columns_;
  std::size_t rows_ = 0;
};

// ---- progress --------------------------------------------------------------------------------------

class Progress {
 public:
  explicit Progress(bool on) : on_(on), start_(std::chrono::steady_clock::now()) {}
  void update(std::size_t done, std::size_t total) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
    const int width = 30;
    const int filled = total ? static_cast<int>(static_cast<double>(width) * static_cast<double>(done) / static_cast<double>(total)) : width;
    std::ostringstream line;
    line << "\rsweep [" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << done << "/" << total << " poses, "
         << static_cast<long long>(rate) << " poses/s";
    if (rate > 0 && done < total) line << ", " << static_cast<long long>(static_cast<double>(total - done) / rate + 0.5) << " s left";
    line << "   ";
    std::cerr << line.str() << std::flush;
    shown_ = true;
  }
  void finish() {
    if (on_ && shown_) std::cerr << "\n" << std::flush;
  }

 private:
  bool on_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
};

int run_sweep(const SweepCliOptions& o) {
  const int given = (o.grid.empty() ? 0 : 1) + (o.samples.empty() ? 0 : 1) + (o.path.empty() ? 0 : 1);
  if (given != 1) throw UsageError("give exactly one of --grid, --samples, --path");
  if (!o.seed.empty() && o.samples.empty()) throw UsageError("--seed needs --samples");
  const Scenario scenario = load_scenario_file(o.scenario);
  if (scenario.state.manipulator_force.size() == 0) {
    throw UsageError(scenario.source +
                     ": manipulator.torque: a sweep needs manipulator.force (the torques are J_task^T F at each pose)");
  }
  const Chain& chain = scenario.chain;
  const int n = chain.dof();
  std::vector<double> to_file(static_cast<std::size_t>(n));  // library units -> file units
  for (int j = 0; j < n; ++j) to_file[static_cast<std::size_t>(j)] = 1.0 / unit_factor(scenario, j);

  analysis::PoseSource poses;
  PathRows path;
  std::vector<analysis::GridAxis> axes;
  std::vector<double> lo, hi;
  std::uint64_t seed = 0;
  if (!o.grid.empty()) {
    axes = parse_grid(o.grid, chain);
    poses.count = analysis::grid_size(chain, axes);
    poses.fill = [&](std::size_t index, JointVector& q, JointVector& q_out) {
      q = scenario.state.q;
      q_out.resize(n);
      for (int j = 0; j < n; ++j) q_out[j] = q[j] * to_file[static_cast<std::size_t>(j)];
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const int j = axes[a].joint;
        q_out[j] = analysis::grid_value(axes, a, index);
        q[j] = q_out[j] * unit_factor(scenario, j);
      }
    };
  } else if (!o.samples.empty()) {
    poses.count = parse_whole(o.samples, "--samples", 1, std::uint64_t{1} << 40);
    if (!o.seed.empty()) seed = parse_whole(o.seed, "--seed", 0, UINT64_MAX);
    try {
      analysis::sample_ranges(chain, lo, hi);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--samples: ") + e.what());
    }
    poses.fill = [&](std::size_t index, JointVector& q, JointVector& q_out) {
      q = analysis::sample_pose(lo, hi, seed, index);
      q_out.resize(n);
      for (int j = 0; j < n; ++j) q_out[j] = q[j] * to_file[static_cast<std::size_t>(j)];
    };
  } else {
    path = read_path(o.path, n);
    poses.count = path.q.size();
    poses.fill = [&](std::size_t index, JointVector& q, JointVector& q_out) {
      q.resize(n);
      q_out.resize(n);
      for (int j = 0; j < n; ++j) {
        q_out[j] = path.q[index][static_cast<std::size_t>(j)];
        q[j] = q_out[j] * unit_factor(scenario, j);
      }
    };
  }
  if (o.threads < 0) throw UsageError("--threads must be >= 1");
  {
    // The Solver's own checks (std::invalid_argument naming the field) before any output.
    const Solver check(scenario.chain, scenario.task, scenario.options);
  }

  const std::vector<FaultSet>& faults = scenario.faults;
  const std::vector<Strategy>& strategies = scenario.strategies;
  const bool has_t = path.has_t;
  std::vector<std::string> columns = {"pose"};
  if (has_t) columns.push_back("t");
  for (int j = 1; j <= n; ++j) columns.push_back("q" + std::to_string(j));
  if (o.per_fault) {
    columns.push_back("locked");
    columns.push_back("jump_at_fault_norm");
    for (Strategy s : strategies) {
      columns.push_back(std::string(to_string(s)) + "_final_jump_norm");
      columns.push_back(std::string(to_string(s)) + "_status");
    }
  } else {
    for (const char* c : {"rank", "status", "fault_sets", "worst_jump_at_fault", "worst_jump_at_fault_locked"}) {
      columns.push_back(c);
    }
    for (Strategy s : strategies) {
      for (const char* c : {"_worst_final_jump", "_worst_locked", "_recoverable", "_failed"}) {
        columns.push_back(std::string(to_string(s)) + c);
      }
    }
  }

  for (const std::string& warning : scenario.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
  OutputFile output(o.output);
  RowWriter writer(output, o.format == "json", columns);
  writer.begin();
  const std::size_t ns = strategies.size();
  std::vector<Cell> cells;
  const auto sink = [&](const analysis::PoseOutcome& p) {
    const auto lead = [&] {
      cells.clear();
      cells.emplace_back(static_cast<long long>(p.index));
      if (has_t) cells.emplace_back(path.t[p.index]);
      for (int j = 0; j < n; ++j) cells.emplace_back(p.q_out[j]);
    };
    const bool ok = p.status >= Status::Ok;
    if (o.per_fault) {
      for (std::size_t f = 0; f < faults.size(); ++f) {
        lead();
        cells.emplace_back(report::locked_label(faults[f]));
        const bool jump = ok && p.statuses[f * ns] != Status::InvalidInput;
        cells.push_back(jump ? Cell(p.jump_at_fault_norm[f]) : Cell());
        for (std::size_t s = 0; s < ns; ++s) {
          const Status status = p.statuses[f * ns + s];
          cells.push_back(status >= Status::Ok ? Cell(p.final_jump_norm[f * ns + s]) : Cell());
          cells.emplace_back(std::string(to_string(status)));
        }
        writer.row(cells);
      }
      return;
    }
    lead();
    const report::FaultSummary summary = analysis::summarise(p, faults, strategies);
    cells.push_back(ok ? Cell(static_cast<long long>(p.rank)) : Cell());
    cells.emplace_back(std::string(to_string(p.status)));
    cells.emplace_back(static_cast<long long>(summary.fault_sets));
    cells.push_back(summary.has_worst_jump ? Cell(summary.worst_jump_at_fault) : Cell());
    cells.push_back(summary.has_worst_jump ? Cell(report::locked_label(summary.worst_jump_locked)) : Cell());
    for (const report::StrategySummary& k : summary.strategies) {
      cells.push_back(k.has_worst ? Cell(k.worst_final_jump) : Cell());
      cells.push_back(k.has_worst ? Cell(report::locked_label(k.worst)) : Cell());
      cells.emplace_back(static_cast<long long>(k.recoverable));
      cells.emplace_back(static_cast<long long>(k.failed));
    }
    writer.row(cells);
  };

  Progress progress(o.progress || ::isatty(STDERR_FILENO) == 1);
  InterruptGuard guard;
  analysis::SweepOptions options;
  options.threads = o.threads;
  options.stop = &g_interrupted;
  options.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  const std::size_t done = analysis::sweep(scenario, faults, poses, sink, options);
  progress.finish();
  if (g_interrupted.load() && done < poses.count) {
    output.abandon();
    std::cerr << "ftforce: interrupted after " << done << " of " << poses.count << " poses"
              << (o.output.empty() ? " (the output above is incomplete)" : "; no output file written") << "\n";
    return kExitInterrupt;
  }
  writer.end();
  output.commit();
  return kExitOk;
}

}  // namespace

void register_sweep(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<SweepCliOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "The fault table of a scenario over a grid, samples or a path of poses");
  sub->add_option("scenario", options->scenario, "Scenario file (YAML, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  sub->add_option("--grid", options->grid, "Grid of poses: joint (from 1), from, to (the scenario's angle unit), count")
      ->type_name("J:FROM:TO:COUNT[,...]");
  sub->add_option("--samples", options->samples, "N poses uniform within the joint limits")->type_name("N");
  sub->add_option("--seed", options->seed, "Seed of --samples (default 0)")->type_name("S");
  sub->add_option("--path", options->path, "CSV of poses: header q1,...,qn (optionally t first)")->type_name("FILE.csv");
  sub->add_flag("--per-fault", options->per_fault, "One row per (pose, fault set)");
  sub->add_option("--format", options->format, "Output format")
      ->check(CLI::IsMember({"csv", "json"}))
      ->type_name("csv|json")
      ->capture_default_str();
  add_output_option(*sub, options->output);
  sub->add_option("--threads", options->threads, "Worker threads (default: the machine's cores)")
      ->check(CLI::PositiveNumber)
      ->type_name("T");
  sub->add_flag("--progress", options->progress, "Show the progress bar even when stderr is not a terminal");
  run.add(sub, [options] { return run_sweep(*options); });
}

}  // namespace ftforce::cli
