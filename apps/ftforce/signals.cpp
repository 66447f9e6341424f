// apps/ftforce/signals.cpp — see signals.hpp. The handler does only async-signal-safe work:
// atomics, unlink, write, _exit.
#include "signals.hpp"

#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>

namespace ftforce::cli::signals {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

std::atomic<int> g_signal{0};
std::atomic<bool> g_stop{false};
std::atomic<bool> g_cooperative{false};
std::atomic<bool> g_finished{false};
std::atomic<bool> g_has_temporary{false};
std::atomic<bool> g_output_requested{false};
char g_temporary[PATH_MAX + 1];  // open() refuses longer names, so every temporary file fits
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

void write_stderr(const char* text) noexcept {
  std::size_t left = std::strlen(text);
  while (left > 0) {
    const ssize_t written = ::write(STDERR_FILENO, text, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return;
    text += written;
    left -= static_cast<std::size_t>(written);
  }
}

[[noreturn]] void end_now(int signal) noexcept {
  const bool removed = g_has_temporary.load() && ::unlink(g_temporary) == 0;
  write_stderr("ftforce: ");
  write_stderr(describe(signal));
  write_stderr(removed || g_output_requested.load() ? "; no output file written\n" : "\n");
  ::_exit(exit_status(signal));
}

extern "C" void on_signal(int signal) {
  if (g_finished.load()) return;
  const int saved_errno = errno;
  int none = 0;
  const bool first = g_signal.compare_exchange_strong(none, signal);
  g_stop.store(true);
  // A second signal ends a cooperative phase too (a loop stuck writing to a stalled pipe).
  if (!g_cooperative.load() || !first) end_now(g_signal.load());
  errno = saved_errno;
}

void fill(sigset_t& set) noexcept {
  sigemptyset(&set);
  for (const int s : kSignals) sigaddset(&set, s);
}

// Before main: a signal in the first milliseconds (while the command line is parsed) is
// handled like any other, not left to an inherited SIG_IGN or the default action.
const bool g_installed_early = (install(), true);

}  // namespace

void install() noexcept {
  struct sigaction action {};
  action.sa_handler = on_signal;
  fill(action.sa_mask);  // one handler at a time
  action.sa_flags = 0;   // no SA_RESTART: a blocking call in a cooperative phase returns EINTR
  for (const int s : kSignals) sigaction(s, &action, nullptr);
  // A signal the parent blocked (and sent before exec, while the program was still loading)
  // is pending: unblocked, it is handled now, not lost.
  sigset_t set;
  fill(set);
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

int received() noexcept { return g_signal.load(); }

const std::atomic<bool>& stop_flag() noexcept { return g_stop; }

int exit_status(int signal) noexcept { return 128 + signal; }

const char* describe(int signal) noexcept {
  switch (signal) {
    case SIGINT: return "interrupted (SIGINT)";
    case SIGTERM: return "terminated (SIGTERM)";
    case SIGHUP: return "hung up (SIGHUP)";
    default: return "stopped by a signal";
  }
}

Cooperative::Cooperative() noexcept { g_cooperative.store(true); }

Cooperative::~Cooperative() { g_cooperative.store(false); }

Blocked::Blocked() noexcept {
  sigset_t set;
  fill(set);
  pthread_sigmask(SIG_BLOCK, &set, &previous_);
}

Blocked::~Blocked() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }

void set_temporary(const std::string& path) noexcept {
  if (path.size() >= sizeof g_temporary) return;
  std::memcpy(g_temporary, path.c_str(), path.size() + 1);
  g_has_temporary.store(true);
}

void clear_temporary() noexcept { g_has_temporary.store(false); }

void output_requested() noexcept { g_output_requested.store(true); }

void output_in_place() noexcept { g_output_requested.store(false); }

void end_now_if_pending() noexcept {
  if (g_finished.load()) return;
  int signal = g_signal.load();
  sigset_t pending;
  if (signal == 0 && sigpending(&pending) == 0) {
    for (const int s : kSignals) {
      if (sigismember(&pending, s) == 1) {
        signal = s;
        break;
      }
    }
  }
  if (signal != 0) end_now(signal);
}

void finished() noexcept { g_finished.store(true); }

}  // namespace ftforce::cli::signals
