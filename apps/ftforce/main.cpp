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
// and exits 2 (CLI11's own messages are reworded in parse_error_message). --help prints the
// help on stdout and exits 0, --version the version (alone: `--version extra` is an error; a
// standard output that cannot take them is exit 2). A complete document in which some
// answers failed (a Solver Status < 0, `solve` and `faults`) exits 3; `sweep` exits 0, its
// rows carrying each pose's status. SIGINT, SIGTERM and SIGHUP end any command with
// 128 + the signal (130, 143, 129) and no --output file (signals.hpp). Anything that is not
// a std::exception exits 70 (EX_SOFTWARE) with "ftforce: internal error".
#include "cli_common.hpp"
#include "signals.hpp"
#include "text.hpp"

#include "ftforce/version.hpp"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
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
  ftforce::cli::register_optimize(app, run);
  ftforce::cli::register_simulate(app, run);
}

int print_error(const std::string& message) {
  std::cerr << "ftforce: error: " << ftforce::cli::one_line(message) << std::endl;
  return ftforce::cli::kExitUsage;
}

using ftforce::cli::echo;

// " (see ftforce sweep --help)" for the subcommand the error belongs to.
std::string see_help(const CLI::App* sub) {
  return std::string(" (see ftforce ") + (sub != nullptr ? sub->get_name() + " " : "") + "--help)";
}

// "unexpected argument 'extra'", "unknown option '--bogus'": the first extra only, echoed.
std::string extras_message(const std::vector<std::string>& extras, const CLI::App* sub) {
  if (extras.empty()) return "unexpected argument" + see_help(sub);
  const std::string& first = extras.front();
  const std::string more = extras.size() > 1 ? " and " + std::to_string(extras.size() - 1) + " more" : "";
  if (first.size() > 1 && first[0] == '-') return "unknown option " + echo(first) + more + see_help(sub);
  return "unexpected argument " + echo(first) + more + see_help(sub);
}

// The option name a CLI11 message starts with ("--grid: ..." or "--base requires --urdf").
std::string leading_name(const std::string& message) {
  const std::size_t end = message.find_first_of(": ");
  return message.substr(0, end);
}

// CLI11's parse errors as ftforce's own one-line messages: CLI11 words them for a developer
// and echoes values raw and whole ("Could not convert: --up-to = 1.5", "The following
// argument was not expected: <5 MB>"). Option values themselves are validated by ftforce
// (cli_common.hpp), so what remains here is the shape of the command line.
std::string parse_error_message(const CLI::App& app, const CLI::ParseError& error) {
  const std::vector<CLI::App*> selected = app.get_subcommands();
  const CLI::App* sub = selected.empty() ? nullptr : selected.back();
  const std::string what = error.what();
  if (sub == nullptr) {
    std::string names;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + s->get_name();
    }
    const std::vector<std::string> rest = app.remaining();
    if (rest.empty()) return "a subcommand is required (subcommands: " + names + ")";
    const std::string& first = rest.front();
    if (!first.empty() && first[0] == '-') return "unknown option " + echo(first) + " (subcommands: " + names + ")";
    return "unknown subcommand " + echo(first) + " (subcommands: " + names + ")";
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&error) != nullptr) return extras_message(sub->remaining(), sub);
  if (dynamic_cast<const CLI::RequiredError*>(&error) != nullptr) {
    // "scenario is required", "--q is required": names of ours, no user value.
    return what + see_help(sub);
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) != nullptr) {
    const std::string name = leading_name(what);
    if (what.find("At Most") != std::string::npos) return name + " is given more than once" + see_help(sub);
    const std::size_t required = what.find(" required ");
    const std::size_t missing = what.rfind(" missing");
    if (required != std::string::npos && missing != std::string::npos && missing > required) {
      return name + " needs a value (" + what.substr(required + 10, missing - required - 10) + ")";
    }
    return name + " needs a value" + see_help(sub);
  }
  if (dynamic_cast<const CLI::ExcludesError*>(&error) != nullptr) {
    const std::size_t at = what.find(" excludes ");
    if (at != std::string::npos) return "give " + what.substr(0, at) + " or " + what.substr(at + 10) + ", not both";
  }
  if (dynamic_cast<const CLI::RequiresError*>(&error) != nullptr) {
    const std::size_t at = what.find(" requires ");
    if (at != std::string::npos) return what.substr(0, at) + " needs " + what.substr(at + 10);
  }
  if (dynamic_cast<const CLI::ValidationError*>(&error) != nullptr) return what;  // ours (one_of, --output)
  if (dynamic_cast<const CLI::ConversionError*>(&error) != nullptr) {
    // Every option takes its value as text (cli_common.hpp): what CLI11 cannot convert is
    // a value given to a flag, "--strict=maybe" ("Could not convert: --strict = maybe").
    constexpr std::string_view kPrefix = "Could not convert: ";
    std::string name = leading_name(what);
    if (what.rfind(kPrefix, 0) == 0) name = what.substr(kPrefix.size(), what.find(" = ") - kPrefix.size());
    if (!name.empty() && name[0] == '-') return name + " is a flag: give it without a value";
  }
  // Anything else CLI11 says, kept short and printable.
  return ftforce::detail::printable(ftforce::detail::shortened(what)) + see_help(sub);
}

// Writes the text of --help or --version; a standard output that cannot take it (a full
// device) is an error, not a silent exit 0.
int print_and_check(const std::string& text) {
  std::cout << text << std::flush;
  if (std::cout) return ftforce::cli::kExitOk;
  const int error = errno;
  return print_error(std::string("cannot write to standard output") + (error != 0 ? ": " + std::string(std::strerror(error)) : ""));
}

}  // namespace

int main(int argc, char** argv) {
  ftforce::cli::signals::install();  // again: the static initialiser did it first
  for (int i = 1; i < argc; ++i) {  // before parsing: a signal during it knows of the file too
    const std::string_view arg = argv[i];
    const bool named = (arg == "--output" && i + 1 < argc && std::string_view(argv[i + 1]) != "-") ||
                       (arg.starts_with("--output=") && arg != "--output=-");
    if (named) ftforce::cli::signals::output_requested();
  }
  try {
    const std::string version = std::string("ftforce ") + ftforce::version() + "\n";
    if (argc >= 2 && std::string(argv[1]) == "--version") {
      if (argc > 2) return print_error("--version takes no other argument; got " + echo(argv[2]));
      return print_and_check(version);
    }
    CLI::App app{"ftforce: keep a cooperative force steady when a robot joint locks", "ftforce"};
    app.require_subcommand(1);
    bool version_flag = false;  // handled above (only as the first argument), listed in --help
    app.add_flag("--version", version_flag, "Print the version and exit");
    CommandRunner run;
    register_all(app, run);
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      return print_and_check(app.help());
    } catch (const CLI::CallForAllHelp&) {
      return print_and_check(app.help("", CLI::AppFormatMode::All));
    } catch (const CLI::ParseError& error) {
      if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(error);
      return print_error(parse_error_message(app, error));
    }
    if (version_flag) return print_error("--version takes no other argument");
    return run.run(app);
  } catch (const ftforce::cli::signals::Interrupted& stop) {
    std::cerr << "ftforce: " << stop.what() << std::endl;
    return ftforce::cli::signals::exit_status(stop.signal());
  } catch (const std::bad_alloc&) {
    return print_error("out of memory (try a smaller input, fewer threads, or raise the memory limit)");
  } catch (const std::exception& error) {
    return print_error(error.what());
  } catch (...) {
    std::cerr << "ftforce: internal error" << std::endl;
    return ftforce::cli::kExitInternal;
  }
}
