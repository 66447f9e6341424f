// apps/ftforce/cli_analysis.hpp — what `solve`, `faults`, `optimize` and `sweep` share beyond
// cli_common.hpp: the run of a scenario with the CLI's refusals, `--up-to K`, and the exit
// status of a document with failed answers.
#pragma once

#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace ftforce::cli {

/// `--up-to K` of `faults` and `optimize`, read before the scenario (a bad K is the first
/// error): K, or 0 when `sub` was not given the option.
[[nodiscard]] int up_to_option(const CLI::App& sub, const std::string& text);

/// The scenario's fault sets replaced by every set of 1..k locked task joints; a k beyond the
/// task's joints is a UsageError "--up-to: ...".
void set_faults_up_to(Scenario& scenario, int k);

/// The scenario's run at its pose (analysis::run with `--strict` as its policy), which refuses
/// what is an error of the input: a state whose finite numbers overflow (ScenarioError naming
/// the largest number of the file, its key and line) and, with `strict` or the file's
/// `on_unreachable: error`, a manipulator.force the arm cannot make (ScenarioError at
/// manipulator.force).
[[nodiscard]] report::Report run_scenario(const Scenario& scenario, bool strict);

/// kExitOk, or kExitFailed (with one line on stderr per failed answer, at most a few) when
/// the report holds a status < 0.
[[nodiscard]] int report_failures(const report::Report& report);

}  // namespace ftforce::cli
