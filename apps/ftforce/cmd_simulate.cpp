// apps/ftforce/cmd_simulate.cpp — `ftforce simulate SCENARIO.yaml [--format csv|json]
// [--output PATH] [--summary]`: the scenario's `simulation:` section run through MuJoCo
// (docs/simulation.md): the time series (CSV rows or JSON columns), or with --summary the
// jumps beside the static model's (and then no series is kept in memory).
//
// Errors (one line on stderr, nothing on stdout, no --output file, exit 2, via main's error
// contract): a scenario that does not parse or validate, one without a `simulation:`
// section, a simulation MuJoCo cannot run or that goes unstable
// (ftforce::sim::SimulationError), a build without MuJoCo. SIGINT before the output is
// written: "interrupted at t = ..." on stderr, no output, exit 130.
#include "cli_common.hpp"

#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>

namespace ftforce::cli {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string format = "csv";
  std::string output;
  bool summary = false;
};

std::atomic<bool> g_simulate_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_simulate_sigint(int) { g_simulate_interrupted.store(true, std::memory_order_relaxed); }

// SIGINT sets the flag while this lives (even where the shell started us with SIGINT
// ignored, as a background job); the previous disposition comes back after.
class SimulateInterruptGuard {
 public:
  SimulateInterruptGuard() {
    g_simulate_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = on_simulate_sigint;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    sigaction(SIGINT, &action, &previous_);
  }
  ~SimulateInterruptGuard() { sigaction(SIGINT, &previous_, nullptr); }
  SimulateInterruptGuard(const SimulateInterruptGuard&) = delete;
  SimulateInterruptGuard& operator=(const SimulateInterruptGuard&) = delete;

 private:
  struct sigaction previous_ {};
};

int interrupted(const std::string& when, const std::string& output) {
  std::cerr << "ftforce: interrupted " << when << (output.empty() ? "" : "; no output file written") << "\n";
  return kExitInterrupt;
}

}  // namespace

void register_simulate(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "Simulate the scenario's fault in time with MuJoCo (its simulation: section)");
  sub->add_option("scenario", options->scenario, "Scenario file with a simulation: section (docs/simulation.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  add_format_option(*sub, options->format, {"csv", "json"});
  add_output_option(*sub, options->output);
  sub->add_flag("--summary", options->summary,
                "Print the summary only (jumps at the fault and at the end beside the static model's)");
  run.add(sub, [options] {
    const SimulateInterruptGuard guard;
    const Scenario scenario = load_scenario_file(options->scenario);
    if (!scenario.simulation) {
      throw UsageError(options->scenario + ": simulation: missing section (ftforce simulate needs one; docs/simulation.md)");
    }
    if (g_simulate_interrupted.load()) return interrupted("before the simulation", options->output);
    sim::RunOptions run_options;
    run_options.keep_series = !options->summary;
    run_options.stop = &g_simulate_interrupted;
    sim::Outcome outcome;
    try {
      outcome = sim::simulate(scenario, run_options);
    } catch (const sim::Interrupted& e) {
      const std::string what = e.what();
      return interrupted(what.substr(what.find("at t = ")), options->output);
    }
    std::string text;
    if (options->summary) {
      text = options->format == "json" ? sim::summary_json(outcome) : sim::summary_csv(outcome);
    } else {
      text = options->format == "json" ? sim::to_json(outcome) : sim::to_csv(outcome);
    }
    if (g_simulate_interrupted.load()) return interrupted("after the simulation, before its output", options->output);
    for (const std::string& note : scenario.notes) std::cerr << "ftforce: note: " << one_line(note) << "\n";  // the q of a pose
    for (const std::string& warning : scenario.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    for (const std::string& warning : outcome.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    write_output(options->output, text);
    return kExitOk;
  });
}

}  // namespace ftforce::cli
