// apps/ftforce/cli_analysis.hpp — what `solve`, `faults` and `sweep` share beyond
// cli_common.hpp: the exit status of a document with failed answers, and a streamed,
// atomic output for the sweep.
#pragma once

#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"

#include <cstdio>
#include <string>

namespace ftforce::cli {

/// The scenario's run at its pose (analysis::run), refusing what is an error of the input:
/// a state whose finite numbers overflow (ScenarioError naming the largest number of the
/// file, its key and line) and, with `strict` or the file's `on_unreachable: error`, a
/// manipulator.force the arm cannot make (ScenarioError at manipulator.force).
[[nodiscard]] report::Report run_scenario(const Scenario& scenario, bool strict);

/// kExitOk, or kExitFailed (with one line on stderr per failed answer, at most a few) when
/// the report holds a status < 0.
[[nodiscard]] int report_failures(const report::Report& report);

/// Output written piece by piece: to standard output, or to a temporary file beside `path`
/// renamed over it by commit(); destroying it uncommitted removes the temporary file, so an
/// interrupted or failed run leaves no partial file. Throws std::runtime_error naming the
/// path and the system error.
class StreamOutput {
 public:
  explicit StreamOutput(std::string path);
  ~StreamOutput();
  StreamOutput(const StreamOutput&) = delete;
  StreamOutput& operator=(const StreamOutput&) = delete;
  void write(const std::string& text);
  void commit();
  /// Removes the temporary file now (safe to call more than once).
  void abandon() noexcept;

 private:
  std::string path_;
  std::string temporary_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

}  // namespace ftforce::cli
