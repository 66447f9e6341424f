// ftforce/threads.hpp — the one thread budget of every parallel front end (`ftforce sweep
// --threads`, analysis::sweep, Python's `sweep(threads=)` and `Solver.solve_batch(threads=)`),
// and how their worker threads are started: a request beyond the budget is refused before any
// work, a thread the system will not give is an error (never std::terminate), and workers
// take no asynchronous signals, so that a program's SIGINT handler runs on the thread that
// started them.
// Room: analysis layer (setup: may allocate and throw). Not for the real-time path.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ftforce {

/// Worker threads allowed per core: more only add memory (a stack and a Solver each) and
/// switching, never speed.
inline constexpr int kThreadsPerCore = 4;

/// The machine's cores as the default thread count (std::thread::hardware_concurrency(),
/// at least 1).
[[nodiscard]] int default_threads() noexcept;

/// The budget: kThreadsPerCore * default_threads().
[[nodiscard]] int max_threads() noexcept;

/// `threads` itself when it is within 1..max_threads(), else std::invalid_argument
/// "<what> 500 is more than the thread budget of 8 (4 per core, 2 cores)" or
/// "<what> 0 is not a whole number of threads >= 1". `what` names the option ("--threads",
/// "threads:").
long long check_threads(long long threads, const std::string& what);

/// A thread the system would not start (std::system_error from std::thread), as a
/// std::runtime_error that says how far it got and what to do: "cannot start more than 2 of 7
/// worker threads: Resource temporarily unavailable (try fewer threads, or raise the memory
/// or process limits)".
class ThreadStartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Starts `count` threads running body(1) .. body(count) (index 0 is the caller's own share
/// of the work), with INT, TERM, HUP and QUIT blocked in each. When one cannot start, calls
/// `stop` (which must make the started bodies return), joins them and throws
/// ThreadStartError; the caller's signal mask is unchanged either way.
void start_workers(std::vector<std::thread>& workers, int count, const std::function<void(int)>& body,
                   const std::function<void()>& stop);

}  // namespace ftforce
