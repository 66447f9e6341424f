// apps/ftforce/cli_common.hpp — what every subcommand of the `ftforce` tool shares:
// registration (CommandRunner), the error contract, the robot option seam, joint-vector
// parsing, output formats and atomic output. See main.cpp for how a subcommand is added.
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ftforce::cli {

/// Exit statuses of the tool.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;      ///< bad input: one line on stderr, nothing on stdout
inline constexpr int kExitFailed = 3;     ///< a complete document, but some answers failed (status < 0)
inline constexpr int kExitInterrupt = 130;  ///< stopped by SIGINT (`sweep`): no --output file
inline constexpr int kExitInternal = 70;  ///< an exception that is not a std::exception (EX_SOFTWARE)

/// A bad input. main prints "ftforce: error: <what()>" on one line and exits kExitUsage,
/// as it does for every std::exception (the library's std::invalid_argument included).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The action of one subcommand, run after parsing succeeded; returns the exit status.
/// It writes its result through write_output and reports bad input by throwing.
using CommandFn = std::function<int()>;

/// Binds each registered subcommand to its action. main parses, then calls run().
class CommandRunner {
 public:
  /// Registers `action` for `subcommand` (a CLI::App made by app.add_subcommand).
  void add(const CLI::App* subcommand, CommandFn action);
  /// Runs the action of the subcommand the user selected; UsageError when none was.
  [[nodiscard]] int run(const CLI::App& app) const;

 private:
  std::vector<std::pair<const CLI::App*, CommandFn>> commands_;
};

// --- the subcommands: one cmd_<name>.cpp each -------------------------------------------------
/// `ftforce robots`: the built-in robot models.
void register_robots(CLI::App& app, CommandRunner& run);
/// `ftforce kinematics`: tool pose, Jacobian and gravity torque at one pose.
void register_kinematics(CLI::App& app, CommandRunner& run);
/// `ftforce solve`: a scenario file through every fault and strategy it lists.
void register_solve(CLI::App& app, CommandRunner& run);
/// `ftforce paper`: the paper's tables reproduced, with the optimum beside them.
void register_paper(CLI::App& app, CommandRunner& run);
/// `ftforce faults`: every fault set of a scenario at its pose, ranked worst first.
void register_faults(CLI::App& app, CommandRunner& run);
/// `ftforce sweep`: the fault table over a grid, random samples or a path of poses.
void register_sweep(CLI::App& app, CommandRunner& run);
/// `ftforce simulate`: the scenario's fault in time (MuJoCo), docs/simulation.md.
void register_simulate(CLI::App& app, CommandRunner& run);
/// `ftforce ik`: inverse kinematics of one pose or a CSV of poses (cmd_ik.cpp).
void register_ik(CLI::App& app, CommandRunner& run);
/// `ftforce optimize`: the configuration of a pose whose worst fault hurts least (cmd_optimize.cpp).
void register_optimize(CLI::App& app, CommandRunner& run);

// --- the robot a subcommand works on --------------------------------------------------------------
/// Where "the robot" comes from: --robot NAME (a built-in model) or --urdf PATH
/// [--base LINK] [--tip LINK]. Subcommands only call the two functions below.
struct RobotSource {
  std::string robot;      ///< built-in robot name (ftforce::robots::names())
  std::string urdf;       ///< URDF file path
  std::string base_link;  ///< URDF base link; empty: the root
  std::string tip_link;   ///< URDF tip link; empty: the default tip
};
/// Adds the options that select the robot to `sub`, storing into `source` (which must
/// outlive parsing).
void add_robot_options(CLI::App& sub, RobotSource& source);
/// The chain the options name; throws UsageError naming the option and the problem.
[[nodiscard]] Chain resolve_robot(const RobotSource& source);

// --- joint values ---------------------------------------------------------------------------------------
/// Parses comma-separated joint values ("0.1, -2,3e-1") for `chain`: exactly chain.dof()
/// finite numbers. With `degrees`, revolute joints are converted from deg to rad
/// (prismatic values stay in m). Throws UsageError naming `option` and the bad value.
[[nodiscard]] Eigen::VectorXd parse_joint_values(const std::string& text, const Chain& chain, bool degrees,
                                                 const std::string& option = "--q");

// --- option values -------------------------------------------------------------------------------------
// Every option value is read by ftforce itself, never by CLI11's typed conversions or range
// checks, whose messages echo the value raw and whole ("Value 0 not in range 0.000000 to
// 1797...(309 digits)"): a bad value is one line naming the option, the value cut at 80
// characters with control characters escaped.
/// A value the user gave, quoted, cut at 80 characters, control characters escaped
/// (src/text.hpp's in_quotes).
[[nodiscard]] std::string echo(const std::string& text);
/// A validator for an option whose value is one of `names` ("--format: 'xml' is not one of:
/// table, json").
[[nodiscard]] CLI::Validator one_of(const std::vector<std::string>& names);
/// The whole number `text` in [lo, hi], else UsageError "<option> '<text>' is not a whole
/// number in lo..hi" (">= lo" when hi is the largest long long).
[[nodiscard]] long long parse_whole_number(const std::string& text, const std::string& option, long long lo,
                                           long long hi);
/// `--threads T`: a whole number within the thread budget (ftforce/threads.hpp), else
/// UsageError ("--threads 500 is more than the thread budget of 8 (4 per core, 2 cores)").
[[nodiscard]] int parse_threads(const std::string& text);

// --- output formats and frames ------------------------------------------------------------------------
enum class Format { Table, Json };
/// Adds `--format table|json` (default table) to `sub`; other values are refused (one_of).
void add_format_option(CLI::App& sub, std::string& format);
/// "table" / "json" -> Format; UsageError otherwise.
[[nodiscard]] Format parse_format(const std::string& text);
/// Adds `--frame base|tool` (default tool, the paper's frame) to `sub`.
void add_frame_option(CLI::App& sub, std::string& frame);
/// "base" / "tool" -> Frame; UsageError otherwise.
[[nodiscard]] Frame parse_frame(const std::string& text);
/// Adds `--output PATH` to `sub` (absent or "-": standard output; an empty PATH is an error).
void add_output_option(CLI::App& sub, std::string& path);
/// Adds `--format F`, F one of `formats` (the first is the help's default when `format` holds it).
void add_format_option(CLI::App& sub, std::string& format, const std::vector<std::string>& formats);

/// Output written piece by piece to `path` (empty or "-": standard output). A regular file,
/// new or existing, gets a temporary file in its folder, renamed over it by commit() (a
/// symbolic link is followed, its target replaced, the link kept; an existing file keeps its
/// mode, and its owner where the process may set it), so a reader never sees a partial file
/// and a failure or an interrupt leaves the old file untouched. A device, a FIFO or a socket
/// is written as it is, never replaced, and its write errors reported (what was written
/// before an interrupt stays written there). Throws std::runtime_error naming the path and
/// the system error.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();  ///< abandon() unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  void write(const std::string& text);
  /// Flushes, syncs and renames the temporary file over the target (closes a device).
  void commit();
  /// Closes and removes the temporary file now (safe to call more than once).
  void abandon() noexcept;

 private:
  [[noreturn]] void give_up(const char* what, int error);
  std::string path_;       // as the user gave it
  std::string target_;     // the regular file replaced (the end of a symlink chain)
  std::string temporary_;  // empty: writing in place (device, FIFO) or to standard output
  int fd_ = -1;            // -1: standard output
  bool committed_ = false;
};

/// All of `text` through one OutputFile: written whole, or not at all for a regular file.
void write_output(const std::string& path, const std::string& text);

/// `value` with `digits` decimals, for tables ("-0.000000" printed as "0.000000").
[[nodiscard]] std::string fixed(double value, int digits = 6);

/// The message as one line (newlines become spaces, trailing space dropped), for stderr.
[[nodiscard]] std::string one_line(const std::string& message);

}  // namespace ftforce::cli
