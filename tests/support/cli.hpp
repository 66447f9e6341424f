// tests/support/cli.hpp — runs the `ftforce` executable (FTFORCE_CLI) as a child process, as
// a user's shell would but without one, for the tests of the command line, the scenario files
// and the examples, and checks its error contract. Touches only fresh folders under the system's temporary directory.
#pragma once

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ftforce::test {

struct CliRun {
  int status = -1;  ///< exit status, or -1 when the process did not exit normally
  std::string out;  ///< everything written to stdout
  std::string err;  ///< everything written to stderr
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A fresh empty folder `ftforce_<name>_<pid>` for one test's files (the pid keeps the
/// tests that ctest runs in parallel apart).
inline std::filesystem::path scratch_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ftforce_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs the CLI with `args` (argv, no shell), capturing stdout and stderr through files.
inline CliRun run_cli(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::filesystem::path dir = scratch_dir("cli_run" + std::to_string(counter++));
  const std::filesystem::path out_path = dir / "stdout", err_path = dir / "stderr";
  std::vector<std::string> strings = {FTFORCE_CLI};
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out_fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int err_fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (out_fd < 0 || err_fd < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0) ::_exit(127);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  CliRun run;
  int status = 0;
  if (pid > 0 && ::waitpid(pid, &status, 0) == pid && WIFEXITED(status)) run.status = WEXITSTATUS(status);
  run.out = read_file(out_path);
  run.err = read_file(err_path);
  std::filesystem::remove_all(dir);
  return run;
}

/// Number of lines, counting an unterminated last one.
inline int count_lines(const std::string& text) {
  int lines = 0;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  return lines + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

/// The call and everything it printed, for failure messages.
inline std::string describe(const std::vector<std::string>& args, const CliRun& run) {
  std::string text = "ftforce";
  for (const std::string& a : args) text += " '" + a + "'";
  return text + "\nstatus " + std::to_string(run.status) + "\nstdout: " + run.out + "\nstderr: " + run.err;
}

/// The CLI's error contract: exit 2, nothing on stdout, one line on stderr that starts
/// "ftforce: error: " and contains every fragment.
inline void expect_cli_error(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
  const CliRun run = run_cli(args);
  EXPECT_EQ(run.status, 2) << describe(args, run);
  EXPECT_TRUE(run.out.empty()) << describe(args, run);
  EXPECT_EQ(count_lines(run.err), 1) << describe(args, run);
  EXPECT_EQ(run.err.rfind("ftforce: error: ", 0), 0u) << describe(args, run);
  for (const std::string& fragment : fragments) {
    EXPECT_NE(run.err.find(fragment), std::string::npos) << "stderr does not name '" << fragment << "'\n"
                                                         << describe(args, run);
  }
}

}  // namespace ftforce::test
