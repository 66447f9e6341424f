// apps/ftforce/signals.hpp — how the `ftforce` tool ends on SIGINT, SIGTERM and SIGHUP, at any
// moment of any command: exit 128 + the signal (130, 143, 129), one line on stderr, and no
// --output file (its temporary file removed). Room: the CLI (apps/ftforce); the library knows
// nothing of signals beyond analysis::SweepOptions::stop.
//
// Two modes. Normally the handler itself ends the program: it removes the temporary output
// file registered here, writes "ftforce: interrupted (SIGINT)" and calls _exit (all three
// async-signal-safe), so a command blocked anywhere (reading a FIFO, opening an output FIFO
// without a reader, parsing, solving) stops at once. While a Cooperative guard lives (the
// sweep's loop), the handler only sets stop_flag(); the loop stops within a pose per thread
// and reports how far it got, then the caller ends the program with exit_status(); a second
// signal ends it at once, as outside the loop (a loop stuck writing to a stalled pipe).
// Worker threads block these signals (ftforce/threads.hpp), so the handler runs on the main
// thread, the only one that registers temporary files.
#pragma once

#include <signal.h>

#include <atomic>
#include <exception>
#include <string>

namespace ftforce::cli::signals {

/// Installs the handlers for SIGINT, SIGTERM and SIGHUP, replacing an inherited SIG_IGN (a
/// background job of a non-interactive shell starts with SIGINT ignored; Ctrl-C or `kill
/// -INT` must still stop ftforce), and unblocks them (one the parent blocked and sent while
/// the program loaded is then handled at once). Called before main (a static initialiser)
/// and again by main; idempotent.
void install() noexcept;

/// The first signal that arrived, 0 when none.
[[nodiscard]] int received() noexcept;

/// True once a signal arrived: what a cooperative loop polls.
[[nodiscard]] const std::atomic<bool>& stop_flag() noexcept;

/// 128 + `signal`: the exit status of a program ended by it.
[[nodiscard]] int exit_status(int signal) noexcept;

/// "interrupted (SIGINT)", "terminated (SIGTERM)", "hung up (SIGHUP)".
[[nodiscard]] const char* describe(int signal) noexcept;

/// While one lives, the signals only set stop_flag() (see the file comment).
class Cooperative {
 public:
  Cooperative() noexcept;
  ~Cooperative();
  Cooperative(const Cooperative&) = delete;
  Cooperative& operator=(const Cooperative&) = delete;
};

/// Blocks the three signals in this thread while it lives: a signal that arrives meanwhile
/// stays pending and is handled when the guard ends (or by end_now_if_pending).
class Blocked {
 public:
  Blocked() noexcept;
  ~Blocked();
  Blocked(const Blocked&) = delete;
  Blocked& operator=(const Blocked&) = delete;

 private:
  sigset_t previous_{};
};

/// The temporary output file the handler removes (a copy of `path`; at most one at a time).
/// Call with the signals Blocked, around the open that creates the file and the unlink or
/// rename that ends it, so that no signal finds the file made and not yet registered.
void set_temporary(const std::string& path) noexcept;
void clear_temporary() noexcept;

/// The command line names an --output file: a signal before it is made says so too ("; no
/// output file written"), as one after it does (main calls this before parsing).
void output_requested() noexcept;
/// The output is a device or FIFO, written in place: an interrupted run may have written to it.
void output_in_place() noexcept;

/// With the signals Blocked: when one of them is pending, or arrived in a cooperative phase,
/// ends the program as the handler does (the registered temporary file removed). The commit
/// of an output file calls it just before its rename: a signal before that point leaves no
/// file, one after it comes too late to stop anything (see finished()).
void end_now_if_pending() noexcept;

/// The output is committed: from now on the signals are ignored (the program is about to
/// exit with its own status, and its output file is complete).
void finished() noexcept;

/// Thrown by a blocking write that a signal interrupted in a cooperative phase; main ends
/// the program with exit_status(signal) and describe(signal).
class Interrupted : public std::exception {
 public:
  explicit Interrupted(int signal) noexcept : signal_(signal) {}
  [[nodiscard]] int signal() const noexcept { return signal_; }
  [[nodiscard]] const char* what() const noexcept override { return describe(signal_); }

 private:
  int signal_;
};

}  // namespace ftforce::cli::signals
