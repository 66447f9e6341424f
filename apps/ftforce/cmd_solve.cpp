// apps/ftforce/cmd_solve.cpp — `ftforce solve SCENARIO.yaml [--format table|json|csv]
// [--output PATH]`: runs every fault set and strategy of a scenario file through one Solver
// and prints the results (formats: docs/scenario-format.md).
//
// Errors (one line on stderr, nothing on stdout, no --output file, exit 2, via main's error
// contract): a scenario that does not parse or validate ("file:line: key: problem"), and a
// Solver Status < 0 ("file: infeasible_before_fault: the pre-fault torque of joint 2 ...").
// A degraded answer (a force jump remains) is a valid answer: exit 0. With --strict (or
// on_unreachable: error in the file) a manipulator.force the arm cannot make is an error.
#include "cli_common.hpp"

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

// Runs the scenario; a state that overflows (finite numbers whose products are not) is
// blamed on the largest number in the file, with its key and line.
report::Report run_naming_overflow(const Scenario& scenario) {
  try {
    return report::run(scenario);
  } catch (const report::SolveError& e) {
    if (e.status() != Status::InvalidInput || scenario.largest.key.empty()) throw;
    throw ScenarioError(scenario.source, scenario.largest.line, scenario.largest.key,
                        scenario.largest.text +
                            " is so large that the forces or torques computed from it overflow a double (it is "
                            "the largest number in the file; scale the problem down)");
  }
}

std::string render(const report::Report& report, const std::string& format) {
  if (format == "json") return report::to_json(report);
  if (format == "csv") return report::to_csv(report);
  if (format == "table") return report::to_table(report);
  throw UsageError("--format '" + format + "' is not one of: table, json, csv");
}

}  // namespace

void register_solve(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<SolveOptions>();
  CLI::App* sub = app.add_subcommand("solve", "Solve the fault sets of a scenario file by each strategy");
  sub->add_option("scenario", options->scenario, "Scenario file (YAML, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  sub->add_option("--format", options->format, "Output format")
      ->check(CLI::IsMember({"table", "json", "csv"}))
      ->type_name("table|json|csv")
      ->capture_default_str();
  add_output_option(*sub, options->output);
  sub->add_flag("--strict", options->strict,
                "A manipulator.force the arm cannot make at this pose is an error (exit 2), not a warning "
                "(as on_unreachable: error in the file)");
  run.add(sub, [options] {
    const Scenario scenario = load_scenario_file(options->scenario);
    const report::Report result = run_naming_overflow(scenario);
    if ((options->strict || scenario.unreachable_is_error) && result.force_unreachable) {
      const std::string problem = report::unreachable_force_problem(result);
      throw ScenarioError(scenario.source, scenario.manipulator_force_line, "manipulator.force",
                          problem.substr(problem.find(": ") + 2) +
                              (options->strict ? " (--strict)" : " (on_unreachable: error)"));
    }
    const std::string text = render(result, options->format);
    // Only once the whole answer exists: warnings (stderr), then the output.
    for (const std::string& warning : result.warnings) std::cerr << "ftforce: warning: " << one_line(warning) << "\n";
    write_output(options->output, text);
    return kExitOk;
  });
}

}  // namespace ftforce::cli
