// tests/support/child.hpp — runs a piece of a test in a child process with a time limit, for
// inputs that once made a loader hang or crash (found by fuzzing): a regression then fails
// that test instead of hanging or killing the whole suite.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <functional>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#define FTFORCE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FTFORCE_TEST_ASAN 1
#endif
#endif

namespace ftforce::test {

/// The text `action` returns, computed in a forked child that SIGALRM ends after `seconds`
/// and that, without AddressSanitizer (which reserves terabytes of address space), may use
/// 4 GB. Else how the child ended: "did not return within N s", "killed by signal N", or
/// "exited with status N (a sanitizer report?)".
inline std::string in_child(const std::function<std::string()>& action, unsigned seconds = 10) {
  std::FILE* file = std::tmpfile();
  if (file == nullptr) return "tmpfile failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::alarm(seconds);
#if !defined(FTFORCE_TEST_ASAN)
    const rlimit memory{4ul << 30, 4ul << 30};
    ::setrlimit(RLIMIT_AS, &memory);
#endif
    const std::string text = action();
    std::fwrite(text.data(), 1, text.size(), file);
    std::fflush(file);
    ::_exit(0);
  }
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid) {
    std::fclose(file);
    return "fork failed";
  }
  std::string text;
  std::rewind(file);
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text += static_cast<char>(c);
  std::fclose(file);
  if (WIFSIGNALED(status)) {
    return WTERMSIG(status) == SIGALRM ? "did not return within " + std::to_string(seconds) + " s"
                                       : "killed by signal " + std::to_string(WTERMSIG(status));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    return "exited with status " + std::to_string(WEXITSTATUS(status)) + " (a sanitizer report?)";
  }
  return text;
}

}  // namespace ftforce::test
