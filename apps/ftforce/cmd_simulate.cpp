// apps/ftforce/cmd_simulate.cpp — `ftforce simulate SCENARIO.yaml [--format csv|json]
// [--output PATH] [--summary]`: the scenario's `simulation:` section run through MuJoCo
// (docs/simulation.md): the time series (CSV rows or JSON columns), or with --summary the
// jumps beside the static model's.
//
// Errors (one line on stderr, nothing on stdout, no --output file, exit 2, via main's error
// contract): a scenario that does not parse or validate, one without a `simulation:`
// section, a simulation MuJoCo cannot run (ftforce::sim::SimulationError), a build
// without MuJoCo.
#include "cli_common.hpp"

#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"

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
    const Scenario scenario = load_scenario_file(options->scenario);
    if (!scenario.simulation) {
      throw UsageError(options->scenario + ": simulation: missing section (ftforce simulate needs one; docs/simulation.md)");
    }
    const sim::Outcome outcome = sim::simulate(scenario);
    std::string text;
    if (options->summary) {
      text = options->format == "json" ? sim::summary_json(outcome) : sim::summary_csv(outcome);
    } else {
      text = options->format == "json" ? sim::to_json(outcome) : sim::to_csv(outcome);
    }
    for (const std::string& note : scenario.notes) std::cerr << "ftforce: note: " << one_line(note) << "\n";  // the q of a pose
    for (const std::string& warning : scenario.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    for (const std::string& warning : outcome.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    write_output(options->output, text);
    return kExitOk;
  });
}

}  // namespace ftforce::cli
