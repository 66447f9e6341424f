// apps/ftforce/cmd_optimize.cpp — `ftforce optimize SCENARIO.yaml [--objective
// worst_final_jump|worst_jump_at_fault|mean_final_jump] [--strategy optimal|robot_first|human_first]
// [--up-to K] [--format table|json|csv] [--output PATH]`: the configuration that holds the
// scenario's TCP pose with the least objective over its fault sets (ftforce/optimize.hpp,
// docs/analysis.md). Room: optimize's front end. Exit 0, or 3 when the `faults` document at
// the chosen q has failed answers; bad input: exit 2 via main's error contract. Signals end it
// as every command (signals.hpp): no --output file.
#include "cli_common.hpp"

#include "ftforce/fault.hpp"
#include "ftforce/optimize.hpp"
#include "ftforce/scenario.hpp"

#include "cli_analysis.hpp"

#include <algorithm>
#include <climits>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

namespace ftforce::cli {
namespace {

struct OptimizeOptions {
  std::string scenario;
  std::string objective = "worst_final_jump";
  std::string strategy = "optimal";
  std::string up_to;  // read by parse_whole_number, not CLI11
  std::string format = "table";
  std::string output;
};

}  // namespace

void register_optimize(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<OptimizeOptions>();
  CLI::App* sub = app.add_subcommand(
      "optimize", "The configuration holding the scenario's TCP pose whose worst fault hurts least");
  sub->add_option("scenario", options->scenario, "Scenario file (YAML, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  sub->add_option("--objective", options->objective,
                  "What is minimised over the fault sets (default worst_final_jump)")
      ->type_name("worst_final_jump|worst_jump_at_fault|mean_final_jump")
      ->check(one_of({"worst_final_jump", "worst_jump_at_fault", "mean_final_jump"}));
  sub->add_option("--strategy", options->strategy, "The strategy whose answers are judged (default optimal)")
      ->type_name("optimal|robot_first|human_first")
      ->check(one_of({"optimal", "robot_first", "human_first"}));
  sub->add_option("--up-to", options->up_to, "Every set of 1..K locked task joints instead of the scenario's faults")
      ->type_name("K");
  add_format_option(*sub, options->format, {"table", "json", "csv"});
  add_output_option(*sub, options->output);
  run.add(sub, [options, sub] {
    const int up_to = up_to_option(*sub, options->up_to);
    Scenario scenario = load_scenario_file(options->scenario);
    if (up_to > 0) set_faults_up_to(scenario, up_to);
    optimize::Options search;
    search.objective = optimize::parse_objective(options->objective);
    search.strategy = *strategy_from_string(options->strategy.c_str());
    // The scenario's own refusals (an overflowing state, on_unreachable: error) at the given q.
    (void)run_scenario(scenario, false);
    const optimize::Outcome outcome = optimize::search(scenario, search);
    std::string text;
    if (options->format == "json") {
      text = optimize::to_json(outcome, scenario);
    } else if (options->format == "csv") {
      text = optimize::to_csv(outcome, scenario);
    } else {
      text = optimize::to_table(outcome, scenario);
    }
    for (const std::string& note : scenario.notes) std::cerr << "ftforce: note: " << one_line(note) << "\n";
    for (const std::string& warning : outcome.faults.warnings) {
      std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    }
    write_output(options->output, text);
    return report_failures(outcome.faults);
  });
}

}  // namespace ftforce::cli
