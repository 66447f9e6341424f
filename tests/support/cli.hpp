// tests/support/cli.hpp — runs the `ftforce` executable (FTFORCE_CLI) as a child process, as
// a user's shell would but without one, for the tests of the command line, the scenario files
// and the examples, and checks its error contract; CliChild runs it as a child the test can
// signal, limit and time. Touches only fresh folders under the system's temporary directory.
#pragma once

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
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

/// How a CliChild ended.
struct CliEnd {
  bool exited = false;     ///< exited normally (status holds its exit status)
  int status = -1;
  int signal = 0;          ///< the signal that killed it, when it did not exit
  bool timed_out = false;  ///< killed by the test after its time limit
  long max_rss_kb = 0;     ///< its peak resident set (wait4's ru_maxrss)
  double seconds = 0.0;    ///< from start to end
};

/// The CLI started as a child process that the test can signal while it runs (no shell):
/// `before_exec` runs in the child between fork and exec (resource limits, signal masks and
/// dispositions, which exec keeps). stdout and stderr go to files of a scratch folder.
class CliChild {
 public:
  explicit CliChild(const std::vector<std::string>& args, const std::function<void()>& before_exec = {})
      : dir_(scratch_dir("cli_child" + std::to_string(counter()++))), start_(std::chrono::steady_clock::now()) {
    std::vector<std::string> strings = {FTFORCE_CLI};
    strings.insert(strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : strings) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
    // The constructor returns once the child has exec'd (the close-on-exec pipe reads EOF),
    // so that a signal the test sends next finds the child's own set-up done.
    int exec_pipe[2] = {-1, -1};
    if (::pipe2(exec_pipe, O_CLOEXEC) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(exec_pipe[0]);
      const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (out_fd < 0 || err_fd < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0) ::_exit(127);
      if (before_exec) before_exec();
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(exec_pipe[1]);
    char byte = 0;
    while (pid_ > 0 && ::read(exec_pipe[0], &byte, 1) < 0 && errno == EINTR) {
    }
    ::close(exec_pipe[0]);
    start_ = std::chrono::steady_clock::now();
  }
  ~CliChild() {
    if (pid_ > 0 && !ended_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  CliChild(const CliChild&) = delete;
  CliChild& operator=(const CliChild&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  bool signal(int number) const { return pid_ > 0 && ::kill(pid_, number) == 0; }
  /// Waits for the end, at most `limit`; then SIGKILL (timed_out).
  CliEnd wait(std::chrono::milliseconds limit = std::chrono::seconds(60)) {
    CliEnd end;
    int status = 0;
    rusage usage{};
    const auto deadline = std::chrono::steady_clock::now() + limit;
    pid_t got = 0;
    while ((got = ::wait4(pid_, &status, WNOHANG, &usage)) == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (got == 0) {
      end.timed_out = true;
      ::kill(pid_, SIGKILL);
      got = ::wait4(pid_, &status, 0, &usage);
    }
    ended_ = true;
    end.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    end.max_rss_kb = usage.ru_maxrss;
    if (got == pid_ && WIFEXITED(status)) {
      end.exited = true;
      end.status = WEXITSTATUS(status);
    } else if (got == pid_ && WIFSIGNALED(status)) {
      end.signal = WTERMSIG(status);
    }
    return end;
  }
  [[nodiscard]] std::string out() const { return read_file(dir_ / "stdout"); }
  [[nodiscard]] std::string err() const { return read_file(dir_ / "stderr"); }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::filesystem::path dir_;
  std::chrono::steady_clock::time_point start_;
  pid_t pid_ = -1;
  bool ended_ = false;
};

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
