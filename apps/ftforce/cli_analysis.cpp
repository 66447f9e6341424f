// apps/ftforce/cli_analysis.cpp — see cli_analysis.hpp.
#include "cli_analysis.hpp"

#include "cli_common.hpp"

#include "ftforce/analysis.hpp"

#include <iostream>
#include <string>

namespace ftforce::cli {

report::Report run_scenario(const Scenario& scenario, bool strict) {
  report::Report result = analysis::run(scenario);
  if (result.status == Status::InvalidInput && !scenario.largest.key.empty()) {
    throw ScenarioError(scenario.source, scenario.largest.line, scenario.largest.key,
                        scenario.largest.text +
                            " is so large that the forces or torques computed from it overflow a double (it is "
                            "the largest number in the file; scale the problem down)");
  }
  if ((strict || scenario.unreachable_is_error) && result.force_unreachable) {
    const std::string problem = report::unreachable_force_problem(result);
    throw ScenarioError(scenario.source, scenario.manipulator_force_line, "manipulator.force",
                        problem.substr(problem.find(": ") + 2) + (strict ? " (--strict)" : " (on_unreachable: error)"));
  }
  return result;
}

int report_failures(const report::Report& report) {
  if (!analysis::any_failed(report)) return kExitOk;
  const std::string prefix = report.source.empty() ? std::string{} : report.source + ": ";
  if (report.status < Status::Ok) {
    std::cerr << "ftforce: " << one_line(prefix + report.message) << "\n";
    return kExitFailed;
  }
  int shown = 0, failed = 0;
  for (const report::FaultReport& f : report.faults) {
    for (std::size_t k = 0; k < f.results.size(); ++k) {
      if (f.results[k].status >= Status::Ok) continue;
      ++failed;
      if (shown < 3 && k < f.messages.size()) {
        std::cerr << "ftforce: " << one_line(prefix + f.messages[k]) << "\n";
        ++shown;
      }
    }
  }
  if (failed > shown) std::cerr << "ftforce: ... " << failed - shown << " more answers failed\n";
  return kExitFailed;
}

}  // namespace ftforce::cli
