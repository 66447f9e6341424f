// apps/ftforce/cmd_faults.cpp — `ftforce faults SCENARIO.yaml [--up-to K] [--format
// table|json|csv|markdown|latex] [--output PATH] [--strict]`: every fault set of the scenario (or every set of 1..K
// locked task joints) at the scenario's pose by each of its strategies, worst first, with a
// summary (docs/analysis.md). The JSON is `solve`'s document with `faults[]` ranked and one
// more object, `summary`. Exit 0, or 3 when some answers failed (the document is complete);
// bad input: exit 2 via main's error contract.
#include "cli_analysis.hpp"
#include "cli_common.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"

#include <algorithm>
#include <climits>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

namespace ftforce::cli {
namespace {

struct FaultsOptions {
  std::string scenario;
  std::string up_to;  // read by parse_whole_number, not CLI11
  std::string format = "table";
  std::string output;
  bool strict = false;
};

}  // namespace

void register_faults(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<FaultsOptions>();
  CLI::App* sub = app.add_subcommand("faults", "Every fault set of a scenario at its pose, ranked worst first");
  sub->add_option("scenario", options->scenario, "Scenario file (YAML, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  sub->add_option("--up-to", options->up_to, "Every set of 1..K locked task joints instead of the scenario's faults")
      ->type_name("K");
  add_format_option(*sub, options->format, {"table", "json", "csv", "markdown", "latex"});
  add_output_option(*sub, options->output);
  sub->add_flag("--strict", options->strict,
                "A manipulator.force the arm cannot make at this pose is an error (as on_unreachable: error)");
  run.add(sub, [options, sub] {
    const int up_to = up_to_option(*sub, options->up_to);
    Scenario scenario = load_scenario_file(options->scenario);
    if (up_to > 0) set_faults_up_to(scenario, up_to);
    report::Report result = run_scenario(scenario, options->strict);
    analysis::rank_faults(result);
    std::string text;
    if (options->format == "json") {
      text = report::to_json(result);
    } else if (options->format == "csv") {
      text = report::to_csv(result);
    } else if (options->format == "markdown") {
      text = report::to_markdown(result);
    } else if (options->format == "latex") {
      text = report::to_latex(result);
    } else {
      text = report::to_ranking_table(result);
    }
    for (const std::string& note : scenario.notes) std::cerr << "ftforce: note: " << one_line(note) << "\n";  // the q of a pose
    for (const std::string& warning : result.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    write_output(options->output, text);
    return report_failures(result);
  });
}

}  // namespace ftforce::cli
