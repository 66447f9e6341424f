// examples/controller/controller_loop.cpp — ftforce in a 1 kHz control loop, as a controller
// would hold it (room: pkg, the example controller; uses the installed package's public API
// only). A Franka Panda holds a 6-D tool-frame wrench with a human; from cycle
// --fault-at on, the fault detector reports joint 4 locked and every cycle computes the
// optimal compensation (model torque limits on G + tau + U, the human's limits).
//
// Per cycle it does what a ros2_control controller's update() does (README "In a ros2_control
// controller"): read the joint positions and the F/T sensor's wrench split into the robot's
// and the human's share, set_state, and, once a fault is reported, solve and command tau + U.
// The inputs here are synthetic (a slow motion around the pose of
// examples/scenarios/panda_wrench.yaml, sensor signals that wander), the Solver is real.
//
// It counts every heap call (operator new and glibc's malloc family, replaced below) while
// the loop runs, and prints the per-cycle time distribution. Exit status 1 if the loop
// touched the heap or a cycle had no answer; 2 for a bad argument.
//
//   controller_loop [--cycles N] [--fault-at CYCLE] [--free-run]
//   (--free-run: no sleeping to the 1 ms deadlines, as fast as the machine goes)
#include <ftforce/ftforce.hpp>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <vector>

// --- the heap witness: every operator new goes through malloc, and malloc is counted ------
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_heap_calls{0};
void note_heap_call() noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_heap_calls.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void* __libc_memalign(std::size_t, std::size_t) noexcept;
void* malloc(std::size_t n) noexcept {
  note_heap_call();
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
  note_heap_call();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  note_heap_call();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) noexcept {
  note_heap_call();
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) noexcept {
  note_heap_call();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) noexcept {
  note_heap_call();
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // new and delete here pair malloc and free
#endif
namespace {
void* checked(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* aligned(std::size_t n, std::align_val_t al) noexcept {
  void* p = nullptr;
  const std::size_t a = std::max(static_cast<std::size_t>(al), sizeof(void*));
  return posix_memalign(&p, a, n == 0 ? 1 : n) == 0 ? p : nullptr;
}
}  // namespace
void* operator new(std::size_t n) { return checked(std::malloc(n == 0 ? 1 : n)); }
void* operator new[](std::size_t n) { return checked(std::malloc(n == 0 ? 1 : n)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void* operator new(std::size_t n, std::align_val_t al) { return checked(aligned(n, al)); }
void* operator new[](std::size_t n, std::align_val_t al) { return checked(aligned(n, al)); }
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept { return aligned(n, al); }
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept { return aligned(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

using namespace ftforce;

// The controller's inputs for one cycle, as its hardware interfaces would give them.
struct Inputs {
  double q[7];             // joint_states: position interfaces, rad
  double robot_wrench[6];  // F/T sensor: the robot's share of the tool-frame wrench (N, N m)
  double human_wrench[6];  // the human's share (a handle sensor, or total minus the robot's)
  bool joint4_locked;      // the fault detector (a drive's status word, a brake's contact)
};

// Synthetic but smooth signals: a slow motion around panda_wrench.yaml's pose, the wrenches
// of that scenario wandering a little, the fault from `fault_at` on. No heap.
void read_interfaces(int cycle, int fault_at, Inputs& in) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  static constexpr double q0[7] = {0.0, -30.0, 0.0, -130.0, 0.0, 110.0, 45.0};  // deg
  static constexpr double robot0[6] = {10, -5, 20, 1.0, -0.5, 0.3};
  static constexpr double human0[6] = {3, 0, 5, 0.2, 0, 0};
  const double t = cycle * 1e-3;
  for (int i = 0; i < 7; ++i) in.q[i] = q0[i] * kPi / 180.0 + 0.1 * std::sin(2 * kPi * 0.2 * t + i);
  for (int i = 0; i < 6; ++i) {
    const double scale = i < 3 ? 1.0 : 0.1;  // N for forces, N m for moments
    in.robot_wrench[i] = robot0[i] + scale * std::sin(2 * kPi * 0.5 * t + 0.7 * i);
    in.human_wrench[i] = human0[i] + 0.5 * scale * std::sin(2 * kPi * 0.3 * t + 1.3 * i);
  }
  in.joint4_locked = cycle >= fault_at;
}

struct Percentiles {
  double median, p99, max;
};
Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {NAN, NAN, NAN};
  std::sort(v.begin(), v.end());
  const auto at = [&](double p) { return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)]; };
  return {at(0.5), at(0.99), v.back()};
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "controller_loop: error: %s (usage: controller_loop [--cycles N] [--fault-at CYCLE] [--free-run])\n",
               why);
  std::exit(2);
}

int count_argument(const char* text, const char* name) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v < 1 || v > 100000000) {
    usage((std::string(name) + " takes a whole number from 1 to 100000000").c_str());
  }
  return static_cast<int>(v);
}

}  // namespace

int main(int argc, char** argv) {
  int cycles = 5000;
  int fault_at = 1000;
  bool free_run = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--free-run") {
      free_run = true;
    } else if ((arg == "--cycles" || arg == "--fault-at") && i + 1 < argc) {
      (arg == "--cycles" ? cycles : fault_at) = count_argument(argv[++i], arg.c_str());
    } else {
      usage(("unknown argument '" + arg.substr(0, 80) + "'").c_str());
    }
  }

  // on_configure: everything that may allocate or throw, once.
  ForceTask task;
  task.frame = Frame::Tool;
  task.components = {Component::Fx, Component::Fy, Component::Fz, Component::Mx, Component::My, Component::Mz};
  task.joints = {0, 1, 2, 3, 4, 5, 6};
  Solver solver(robots::panda(), task);  // model torque limits, bounding G + tau + U
  Cooperation state;
  state.q.resize(7);
  state.manipulator_force.resize(6);
  state.human_force.resize(6);
  state.human_min.resize(6);
  state.human_max.resize(6);
  state.human_min << -10, -10, -15, -2, -2, -1;
  state.human_max << 10, 10, 15, 2, 2, 1;
  const FaultSet joint4{3};  // 0-based: the elbow, joint 4 as the user counts
  Result out;
  Inputs in{};
  std::vector<double> before_us, after_us;
  before_us.reserve(static_cast<std::size_t>(cycles));
  after_us.reserve(static_cast<std::size_t>(cycles));
  int statuses[16] = {};  // Status + 8
  int no_answer = 0, missed = 0;
  double jump_at_fault = NAN, final_jump = NAN, max_change = 0.0;

  // on_activate .. on_deactivate: the loop. Nothing below touches the heap.
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  g_counting.store(true);
  for (int cycle = 0; cycle < cycles; ++cycle) {
    read_interfaces(cycle, fault_at, in);
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < 7; ++i) state.q[i] = in.q[i];
    for (int i = 0; i < 6; ++i) {
      state.manipulator_force[i] = in.robot_wrench[i];
      state.human_force[i] = in.human_wrench[i];
    }
    Status status = solver.set_state(state);
    if (status == Status::Ok && in.joint4_locked) status = solver.solve(joint4, Strategy::Optimal, out);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    (in.joint4_locked ? after_us : before_us).push_back(us);  // within the reserved capacity
    if (static_cast<int>(status) < 0) ++no_answer;
    if (in.joint4_locked) {
      ++statuses[std::clamp(static_cast<int>(status) + 8, 0, 15)];
      if (static_cast<int>(status) >= 0) {
        // write_command: the healthy joints' effort tau + U (out.torque); U = out.torque_change.
        jump_at_fault = out.jump_at_fault_norm;
        final_jump = out.final_jump_norm;
        max_change = std::max(max_change, out.torque_change.cwiseAbs().maxCoeff());
      }
    }
    if (!free_run) {
      deadline.tv_nsec += 1000000;
      if (deadline.tv_nsec >= 1000000000) {
        deadline.tv_nsec -= 1000000000;
        ++deadline.tv_sec;
      }
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (now.tv_sec > deadline.tv_sec || (now.tv_sec == deadline.tv_sec && now.tv_nsec > deadline.tv_nsec)) ++missed;
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    }
  }
  g_counting.store(false);
  const long heap_calls = g_heap_calls.load();

  std::printf("ftforce %s (headers %s): Panda, 6-D tool-frame wrench, optimal, model torque limits, human limits\n",
              version(), FTFORCE_VERSION_STRING);
  std::printf("%d cycles at 1 kHz (%s); joint 4 locked from cycle %d (t = %.3f s)\n", cycles,
              free_run ? "free-running" : "paced", fault_at, fault_at * 1e-3);
  std::printf("heap calls in the loop: %ld\n", heap_calls);
  std::printf("per cycle, us         cycles   median      p99      max\n");
  const Percentiles b = percentiles(before_us), a = percentiles(after_us);
  std::printf("before the fault    %8zu %8.2f %8.2f %8.2f   (set_state)\n", before_us.size(), b.median, b.p99, b.max);
  std::printf("after the fault     %8zu %8.2f %8.2f %8.2f   (set_state + solve)\n", after_us.size(), a.median, a.p99,
              a.max);
  if (!free_run) std::printf("missed 1 ms deadlines: %d\n", missed);
  std::printf("statuses after the fault:");
  for (int s = 0; s < 16; ++s) {
    if (statuses[s] > 0) std::printf(" %s %d", to_string(static_cast<Status>(s - 8)), statuses[s]);
  }
  std::printf("\nlast cycle: jump at the fault %.3f, final jump %.3g (N and N m); largest |U| over the loop %.3f N m\n",
              jump_at_fault, final_jump, max_change);
  if (heap_calls != 0) std::fprintf(stderr, "controller_loop: error: the loop made %ld heap calls\n", heap_calls);
  if (no_answer != 0) std::fprintf(stderr, "controller_loop: error: %d cycles had no answer\n", no_answer);
  return heap_calls == 0 && no_answer == 0 ? 0 : 1;
}
