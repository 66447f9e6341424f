// apps/ftforce/main.cpp — the `ftforce` command-line tool: parsing, dispatch, errors.
//
// Adding a subcommand (e.g. `solve`, `paper`):
//   1. Write apps/ftforce/cmd_<name>.cpp defining
//        void register_<name>(CLI::App& app, CommandRunner& run);
//      It creates the subcommand (app.add_subcommand), binds its options to an options
//      struct held by a std::shared_ptr, reuses the shared options of cli_common.hpp
//      (add_robot_options + resolve_robot for "the robot", add_format_option,
//      add_frame_option, add_output_option, parse_joint_values), and registers its action
//      with run.add(sub, [options] { ...; write_output(options->output, text); return kExitOk; }).
//      The action runs only after the whole command line parsed. It must build its complete
//      output before writing it, so that an error leaves stdout empty.
//   2. Declare register_<name> in cli_common.hpp, call it in register_all below, and add
//      the file to add_executable(ftforce_cli ...) in CMakeLists.txt.
//
// Error contract (tests/test_cli.cpp checks it): a bad input of any kind — a CLI11 parse
// error, a UsageError, any std::exception (the library's std::invalid_argument naming the
// field) — prints exactly one line "ftforce: error: <what>" on stderr, nothing on stdout,
// and exits 2. --help prints the help on stdout and exits 0, --version the version. A complete document in which
// some answers failed (a Solver Status < 0, `solve` and `faults`) exits 3; a sweep stopped
// by Ctrl-C exits 130. Anything that is not a std::exception exits 70 (EX_SOFTWARE) with
// "ftforce: internal error".
#include "cli_common.hpp"
#include "ftforce/version.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

namespace {

using ftforce::cli::CommandRunner;

void register_all(CLI::App& app, CommandRunner& run) {
  ftforce::cli::register_robots(app, run);
  ftforce::cli::register_kinematics(app, run);
  ftforce::cli::register_ik(app, run);
  ftforce::cli::register_solve(app, run);
  ftforce::cli::register_paper(app, run);
  ftforce::cli::register_faults(app, run);
  ftforce::cli::register_sweep(app, run);
  ftforce::cli::register_simulate(app, run);
}

int print_error(const std::string& message) {
  std::cerr << "ftforce: error: " << ftforce::cli::one_line(message) << std::endl;
  return ftforce::cli::kExitUsage;
}

// CLI11 reports "A subcommand is required" for `ftforce frobnicate`; say what was wrong.
std::string parse_error_message(const CLI::App& app, const CLI::ParseError& error) {
  if (!app.get_subcommands().empty()) return error.what();
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  const std::vector<std::string> rest = app.remaining();
  if (rest.empty()) return "a subcommand is required (subcommands: " + names + ")";
  const std::string& first = rest.front();
  if (!first.empty() && first[0] == '-') return "unknown option '" + first + "' (subcommands: " + names + ")";
  return "unknown subcommand '" + first + "' (subcommands: " + names + ")";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"ftforce: keep a cooperative force steady when a robot joint locks", "ftforce"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("ftforce ") + ftforce::version(), "Print the version and exit");
    CommandRunner run;
    register_all(app, run);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
      if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(error);  // --help, --version
      return print_error(parse_error_message(app, error));
    }
    return run.run(app);
  } catch (const std::exception& error) {
    return print_error(error.what());
  } catch (...) {
    std::cerr << "ftforce: internal error" << std::endl;
    return ftforce::cli::kExitInternal;
  }
}
