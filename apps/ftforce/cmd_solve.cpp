// apps/ftforce/cmd_solve.cpp — `ftforce solve SCENARIO.yaml [--format table|json|csv|markdown|latex]
// [--output PATH]`: runs every fault set and strategy of a scenario file through one Solver
// and prints the results (formats: docs/scenario-format.md).
//
// Errors (one line on stderr, nothing on stdout, no --output file, exit 2, via main's error
// contract): a scenario that does not parse or validate ("file:line: key: problem"); a state
// whose numbers overflow, naming the largest number of the file; and with --strict (or
// on_unreachable: error in the file) a manipulator.force the arm cannot make.
// A Solver Status < 0 (e.g. "infeasible_before_fault: the pre-fault torque of joint 2 ...")
// is not an error of the input: the document is complete, that result carries its status
// and message, and the exit status is 3. A degraded answer (a force jump remains) is a
// valid answer: exit 0.
#include "cli_analysis.hpp"
#include "cli_common.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace ftforce::cli {
namespace {

struct SolveOptions {
  std::string scenario;
  std::string format = "table";
  std::string output;
  bool strict = false;
};

std::string render(const report::Report& report, const std::string& format) {
  if (format == "json") return report::to_json(report);
  if (format == "csv") return report::to_csv(report);
  if (format == "table") return report::to_table(report);
  if (format == "markdown") return report::to_markdown(report);
  if (format == "latex") return report::to_latex(report);
  throw UsageError("--format '" + format + "' is not one of: table, json, csv, markdown, latex");
}

}  // namespace

void register_solve(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<SolveOptions>();
  CLI::App* sub = app.add_subcommand("solve", "Solve the fault sets of a scenario file by each strategy");
  sub->add_option("scenario", options->scenario, "Scenario file (YAML, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  add_format_option(*sub, options->format, {"table", "json", "csv", "markdown", "latex"});
  add_output_option(*sub, options->output);
  sub->add_flag("--strict", options->strict,
                "A manipulator.force the arm cannot make at this pose is an error (exit 2), not a warning "
                "(as on_unreachable: error in the file)");
  run.add(sub, [options] {
    const Scenario scenario = load_scenario_file(options->scenario);
    const report::Report result = run_scenario(scenario, options->strict);
    const std::string text = render(result, options->format);
    // Only once the whole answer exists: warnings (stderr), then the output.
    for (const std::string& note : scenario.notes) std::cerr << "ftforce: note: " << one_line(note) << "\n";  // the q of a pose
    for (const std::string& warning : result.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    write_output(options->output, text);
    return report_failures(result);
  });
}

}  // namespace ftforce::cli
