// apps/ftforce/cli_analysis.cpp — see cli_analysis.hpp.
#include "cli_analysis.hpp"

#include "cli_common.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/fault.hpp"

#include <algorithm>
#include <climits>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

namespace ftforce::cli {

int up_to_option(const CLI::App& sub, const std::string& text) {
  if (sub.count("--up-to") == 0) return 0;
  // A whole number here; its range (the task's joints) is the library's check in set_faults_up_to.
  const long long value = parse_whole_number(text, "--up-to", 1, std::numeric_limits<long long>::max());
  return static_cast<int>(std::min<long long>(value, INT_MAX));
}

void set_faults_up_to(Scenario& scenario, int k) {
  try {
    scenario.faults = fault_sets_up_to(scenario.task.joints, k);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--up-to: ") + e.what());
  }
}

report::Report run_scenario(const Scenario& scenario, bool strict) {
  analysis::Policy policy;
  policy.strict = strict;
  return analysis::run(scenario, policy);  // the library applies the scenario's policies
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
