// threads.cpp — the thread budget and the start of worker threads (see ftforce/threads.hpp).
#include "ftforce/threads.hpp"

#include "workers_alive.hpp"

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <new>
#include <system_error>

namespace ftforce {
namespace {

std::atomic<int> g_workers_alive{0};  // threads of start_workers whose body has not returned

// Blocks the asynchronous signals a program handles (INT, TERM, HUP, QUIT) in this thread
// while it lives; threads started meanwhile inherit the mask.
class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    for (const int signal : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, signal);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalsBlocked() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalsBlocked(const SignalsBlocked&) = delete;
  SignalsBlocked& operator=(const SignalsBlocked&) = delete;

 private:
  sigset_t previous_{};
};

}  // namespace

int default_threads() noexcept { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

int max_threads() noexcept { return kThreadsPerCore * default_threads(); }

long long check_threads(long long threads, const std::string& what) {
  if (threads < 1) throw std::invalid_argument(what + " " + std::to_string(threads) + " is not a whole number of threads >= 1");
  if (threads > max_threads()) {
    const int cores = default_threads();
    throw std::invalid_argument(what + " " + std::to_string(threads) + " is more than the thread budget of " +
                                std::to_string(max_threads()) + " (" + std::to_string(kThreadsPerCore) +
                                " per core, " + std::to_string(cores) + (cores == 1 ? " core)" : " cores)"));
  }
  return threads;
}

void start_workers(std::vector<std::thread>& workers, int count, const std::function<void(int)>& body,
                   const std::function<void()>& stop) {
  std::string problem;
  int index = 1;
  {
    const SignalsBlocked blocked;
    try {
      workers.reserve(workers.size() + static_cast<std::size_t>(std::max(count, 0)));
      for (; index <= count; ++index) {
        g_workers_alive.fetch_add(1);
        try {
          workers.emplace_back([body, index] {
            struct Leave {
              ~Leave() { g_workers_alive.fetch_sub(1); }
            } leave;
            body(index);
          });
        } catch (...) {
          g_workers_alive.fetch_sub(1);
          throw;
        }
      }
    } catch (const std::system_error& e) {
      problem = std::strerror(e.code().value());
    } catch (const std::bad_alloc&) {
      problem = "out of memory";
    }
  }
  if (problem.empty()) return;
  stop();
  for (std::thread& w : workers) {
    if (w.joinable()) w.join();
  }
  workers.clear();
  throw ThreadStartError("cannot start more than " + std::to_string(index - 1) + " of " + std::to_string(count) +
                         " worker threads: " + problem + " (try fewer threads, or raise the memory or process limits)");
}

int workers_alive() noexcept { return g_workers_alive.load(); }

}  // namespace ftforce
