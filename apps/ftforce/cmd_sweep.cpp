// apps/ftforce/cmd_sweep.cpp — `ftforce sweep SCENARIO.yaml (--grid J:FROM:TO:COUNT[,...] |
// --samples N [--seed S] | --path FILE.csv [--max-step STEP] | --cartesian-grid x:FROM:TO:COUNT,...)
// [--per-fault] [--format csv|json] [--output PATH]
// [--threads T] [--progress] [--strict]`: the scenario's fault table at many poses (docs/analysis.md).
//
// A thin layer over ftforce/sweep.hpp (what the options mean, the columns, the rows' text;
// shared with the Python package) and analysis::sweep (the solving): it writes the rows as
// they come (in pose order, whatever T), shows a progress bar on stderr when stderr is a
// terminal or with --progress, and stops on Ctrl-C (SIGINT; SIGTERM and SIGHUP alike) within
// a pose per thread: exit 128 + the signal (130), no --output file, the number of poses done
// on stderr (signals.hpp; a signal before the loop ends the program at once, the same way).
// A pose without an answer is a row with its status (exit 0: the rows say it). Bad input: one
// line on stderr, nothing on stdout, no file, exit 2 (main's contract).
#include "cli_analysis.hpp"
#include "cli_common.hpp"

#include "signals.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/sweep.hpp"
#include "ftforce/threads.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace ftforce::cli {
namespace {

struct SweepCliOptions {
  std::string scenario;
  std::string grid;
  std::string samples;
  std::string seed;
  std::string path;
  std::string cartesian_grid;  // ik: TCP positions on a grid
  std::string max_step;
  bool per_fault = false;
  std::string format = "csv";
  std::string output;
  std::string threads;  // read by parse_threads: the budget's message, not CLI11's
  bool progress = false;
  bool strict = false;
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
  sweep::PoseSpec spec;
  spec.grid = o.grid;
  spec.samples = o.samples;
  spec.seed = o.seed;
  spec.path = o.path;
  spec.cartesian_grid = o.cartesian_grid;
  spec.max_step = o.max_step;
  sweep::check_spec(spec);  // before the scenario is read
  const int threads = o.threads.empty() ? 0 : parse_threads(o.threads);
  const Scenario scenario = load_scenario_file(o.scenario);
  const sweep::Plan plan(scenario, spec, o.per_fault);

  for (const std::string& note : scenario.notes) std::cerr << "ftforce: note: " << one_line(note) << "\n";  // the q of a pose
  for (const std::string& warning : scenario.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
  for (const std::string& warning : plan.warnings()) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
  OutputFile output(o.output);
  sweep::RowWriter writer(plan, o.format == "json" ? sweep::Format::Json : sweep::Format::Csv);
  output.write(writer.begin());
  std::string text;
  const auto sink = [&](const analysis::PoseOutcome& p, std::size_t index) {
    text.clear();
    writer.append(p, index, text);
    output.write(text);
  };

  Progress progress(o.progress || ::isatty(STDERR_FILENO) == 1);
  analysis::SweepOptions options;
  options.threads = threads;
  options.stop = &signals::stop_flag();
  options.policy.strict = o.strict;
  options.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  std::size_t done = 0;
  {
    // The loop stops within a pose per thread on INT, TERM or HUP, and says how far it got.
    const signals::Cooperative cooperative;
    done = plan.run(0, plan.size(), sink, options);
  }
  progress.finish();
  if (const int signal = signals::received(); signal != 0) {
    output.abandon();
    std::cerr << "ftforce: " << signals::describe(signal) << " after " << done << " of " << plan.size() << " poses"
              << (o.output.empty() || o.output == "-" ? " (the output above is incomplete)"
                                                      : "; no output file written")
              << "\n";
    return signals::exit_status(signal);
  }
  output.write(writer.end());
  for (const std::string& warning : writer.warnings()) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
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
  sub->add_option("--path", options->path,
                  "CSV of poses: header q1,...,qn, or TCP poses x,y,z[,qx,qy,qz,qw] (m, base frame; inverse kinematics "
                  "seeded by the previous pose), optionally t first")->type_name("FILE.csv");
  sub->add_option("--cartesian-grid", options->cartesian_grid,
                  "Grid of TCP positions at the scenario's orientation: axis (x, y, z), from, to (m), count")
      ->type_name("x:FROM:TO:COUNT[,...]");
  sub->add_option("--max-step", options->max_step,
                  "Cartesian --path: flag a row whose largest revolute joint change from the previous pose exceeds "
                  "this (the scenario's angle unit; default 10 deg)")->type_name("STEP");
  sub->add_flag("--per-fault", options->per_fault, "One row per (pose, fault set)");
  add_format_option(*sub, options->format, {"csv", "json"});
  add_output_option(*sub, options->output);
  sub->add_option("--threads", options->threads,
                  "Worker threads (default: the machine's cores; at most " + std::to_string(kThreadsPerCore) +
                      " per core)")
      ->type_name("T");
  sub->add_flag("--progress", options->progress, "Show the progress bar even when stderr is not a terminal");
  sub->add_flag("--strict", options->strict,
                "A pose where the arm cannot make manipulator.force has no answer (status force_unreachable), as "
                "on_unreachable: error in the file");
  run.add(sub, [options] { return run_sweep(*options); });
}

}  // namespace ftforce::cli
