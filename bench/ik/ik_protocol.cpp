// bench/ik/ik_protocol.cpp — `ftforce_bench_ik`: inverse kinematics by the field's protocol
// (TRAC-IK's README), ftforce's IkSolver beside KDL's ChainIkSolverPos_NR_JL and
// ChainIkSolverPos_LMA on the same chains, in one run. Room: ik's benchmark; reads ik,
// kinematics, robots, urdf and KDL. A program of its own, not a Google Benchmark case: one
// run is a fixed count of solves per robot and solver, and what it reports is a success
// rate beside the mean time (BENCHMARKS.md, "Inverse kinematics").
//
// Protocol, per robot: N joint vectors uniform within the joint limits (seeded), the tool
// pose of each as the target, full pose, seeded from the middle of the joint ranges. A
// solve succeeds when the answer lies within the joint limits and its tool pose, by
// ftforce's forward kinematics, is within the tolerance of the target in position (m) and
// in orientation (the angle, rad) -- whatever the solver claims. ftforce: a 5 ms wall-time
// budget per solve. KDL: its own iteration caps (NR_JL 100 iterations, LMA 500), eps = the
// tolerance, LMA with unit weights on all six error rows; LMA ignores joint limits, so its
// answers outside them count as failures.
//
//   ftforce_bench_ik [--count N] [--robots panda,iiwa14,ur5e,puma560,ur5_urdf]
//                    [--solvers ftforce,kdl_nr_jl,kdl_lma] [--tolerance T] [--budget S]
//                    [--clock wall|cpu] [--seed S]
// --clock cpu measures ftforce's budget on the thread's CPU time: on a machine shared with
// other builds it gives the success rate an idle machine gives in that wall time.
//
// Prints one Markdown table (stdout): robot, solver, success rate, mean / median / p99 /
// max wall time per solve (ms) and the mean CPU time of the thread (ms), which a machine
// shared with other work inflates less than the wall time.
#include "ftforce/ik.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"
#include "support/kdl_model.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::Transform;

struct Settings {
  int count = 10000;
  std::vector<std::string> robots{"panda", "iiwa14", "ur5e", "puma560", "ur5_urdf"};
  std::vector<std::string> solvers{"ftforce", "kdl_nr_jl", "kdl_lma"};
  double tolerance = 1e-5;
  double budget = 0.005;
  ftforce::IkClock clock = ftforce::IkClock::Wall;
  std::uint64_t seed = 1;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::size_t end = comma == std::string::npos ? text.size() : comma;
    if (end > start) out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

Settings parse(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--count") {
      s.count = std::stoi(value());
      if (s.count < 1) throw std::invalid_argument("--count must be >= 1");
    } else if (arg == "--robots") {
      s.robots = split(value());
    } else if (arg == "--solvers") {
      s.solvers = split(value());
    } else if (arg == "--tolerance") {
      s.tolerance = std::stod(value());
      if (!(s.tolerance > 0.0)) throw std::invalid_argument("--tolerance must be > 0");
    } else if (arg == "--budget") {
      s.budget = std::stod(value());
      if (!(s.budget > 0.0)) throw std::invalid_argument("--budget must be > 0");
    } else if (arg == "--clock") {
      const std::string c = value();
      if (c != "wall" && c != "cpu") throw std::invalid_argument("--clock must be wall or cpu");
      s.clock = c == "wall" ? ftforce::IkClock::Wall : ftforce::IkClock::Cpu;
    } else if (arg == "--seed") {
      s.seed = std::stoull(value());
    } else {
      throw std::invalid_argument("unknown option '" + arg +
                                  "' (options: --count, --robots, --solvers, --tolerance, --budget, --clock, --seed)");
    }
  }
  return s;
}

Chain robot(const std::string& name) {
  // The bundled UR5 URDF is found beside the binary (build/share/ftforce/robots).
  if (name == "ur5_urdf") return ftforce::urdf::load_named("ur-noetic_ur5.urdf").chain;
  return ftforce::robots::by_name(name);
}

// splitmix64 -> [0, 1): the same joint vectors with any standard library.
double uniform(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Solves one target from `seed` into `q`; the verdict is the caller's.
using SolveFn = std::function<void(const Transform& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q)>;

struct Row {
  std::string robot, solver;
  int count = 0, reached = 0;
  double mean_ms = 0, median_ms = 0, p99_ms = 0, max_ms = 0, cpu_mean_ms = 0;
};

Row run(const std::string& robot_name, const std::string& solver_name, const Chain& chain,
        const std::vector<Eigen::VectorXd>& targets_q, const SolveFn& solve, double tolerance) {
  const int n = chain.dof();
  Eigen::VectorXd seed(n), q(n);
  for (int i = 0; i < n; ++i) {
    const ftforce::Joint& j = chain.joint(i);
    seed[i] = std::isfinite(j.q_min) && std::isfinite(j.q_max) ? 0.5 * (j.q_min + j.q_max)
                                                              : std::clamp(0.0, j.q_min, j.q_max);
  }
  Row row{robot_name, solver_name, static_cast<int>(targets_q.size()), 0, 0, 0, 0, 0, 0};
  std::vector<double> wall(targets_q.size());
  double cpu = 0.0;
  for (std::size_t k = 0; k < targets_q.size(); ++k) {
    const Transform target = ftforce::tool_pose(chain, targets_q[k]);
    q = seed;
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    solve(target, seed, q);
    const auto t1 = std::chrono::steady_clock::now();
    cpu += cpu_seconds() - c0;
    wall[k] = std::chrono::duration<double, std::milli>(t1 - t0).count();
    bool ok = q.size() == n && q.allFinite();
    for (int i = 0; ok && i < n; ++i) ok = q[i] >= chain.joint(i).q_min && q[i] <= chain.joint(i).q_max;
    if (ok) {
      const Transform reached = ftforce::tool_pose(chain, q);
      const double position = (reached.translation() - target.translation()).norm();
      const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(target.linear().transpose() * reached.linear())).angle();
      ok = position <= tolerance && angle <= tolerance;
    }
    row.reached += ok ? 1 : 0;
  }
  double total = 0.0;
  for (const double w : wall) total += w;
  row.mean_ms = total / static_cast<double>(wall.size());
  row.cpu_mean_ms = 1e3 * cpu / static_cast<double>(wall.size());
  std::sort(wall.begin(), wall.end());
  row.median_ms = wall[wall.size() / 2];
  row.p99_ms = wall[std::min(wall.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(wall.size())))];
  row.max_ms = wall.back();
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Settings s = parse(argc, argv);
    std::printf("IK protocol: %d random configurations per robot, full pose at %g (m, rad), seeded from the middle "
                "of the joint ranges; ftforce budget %g ms of %s time\n\n",
                s.count, s.tolerance, 1e3 * s.budget, s.clock == ftforce::IkClock::Wall ? "wall" : "CPU");
    std::printf("| robot | solver | success | mean ms | median ms | p99 ms | max ms | CPU mean ms |\n");
    std::printf("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    for (const std::string& name : s.robots) {
      const Chain chain = robot(name);
      const int n = chain.dof();
      std::uint64_t stream = s.seed;
      std::vector<Eigen::VectorXd> targets(static_cast<std::size_t>(s.count), Eigen::VectorXd(n));
      for (Eigen::VectorXd& q : targets) {
        for (int i = 0; i < n; ++i) {
          const ftforce::Joint& j = chain.joint(i);
          const double lo = std::isfinite(j.q_min) ? j.q_min : -M_PI;
          const double hi = std::isfinite(j.q_max) ? j.q_max : M_PI;
          q[i] = lo + uniform(stream) * (hi - lo);
        }
      }
      const KDL::Chain kdl = ftforce::test::kdl_chain(chain);
      KDL::JntArray q_min(static_cast<unsigned>(n)), q_max(static_cast<unsigned>(n));
      for (int i = 0; i < n; ++i) {
        q_min(static_cast<unsigned>(i)) = chain.joint(i).q_min;
        q_max(static_cast<unsigned>(i)) = chain.joint(i).q_max;
      }
      for (const std::string& solver : s.solvers) {
        Row row;
        if (solver == "ftforce") {
          ftforce::IkOptions options;
          options.position_tolerance = options.orientation_tolerance = s.tolerance;
          options.time_budget = s.budget;
          options.clock = s.clock;
          ftforce::IkSolver ik(chain, options);
          ftforce::IkResult result;
          row = run(name, solver, chain, targets,
                    [&](const Transform& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q) {
                      ik.solve(target, seed, result);
                      q = result.q;
                    },
                    s.tolerance);
        } else if (solver == "kdl_nr_jl") {
          KDL::ChainFkSolverPos_recursive fk(kdl);
          KDL::ChainIkSolverVel_pinv vel(kdl);
          KDL::ChainIkSolverPos_NR_JL ik(kdl, q_min, q_max, fk, vel, 100, s.tolerance);
          KDL::JntArray in(static_cast<unsigned>(n)), out(static_cast<unsigned>(n));
          row = run(name, solver, chain, targets,
                    [&](const Transform& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q) {
                      in.data = seed;
                      ik.CartToJnt(in, ftforce::test::to_kdl(target), out);
                      q = out.data;
                    },
                    s.tolerance);
        } else if (solver == "kdl_lma") {
          Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
          KDL::ChainIkSolverPos_LMA ik(kdl, weights, s.tolerance, 500);
          KDL::JntArray in(static_cast<unsigned>(n)), out(static_cast<unsigned>(n));
          row = run(name, solver, chain, targets,
                    [&](const Transform& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q) {
                      in.data = seed;
                      ik.CartToJnt(in, ftforce::test::to_kdl(target), out);
                      q = out.data;
                    },
                    s.tolerance);
        } else {
          throw std::invalid_argument("unknown solver '" + solver + "' (solvers: ftforce, kdl_nr_jl, kdl_lma)");
        }
        std::printf("| %s | %s | %.2f %% | %.4f | %.4f | %.4f | %.3f | %.4f |\n", row.robot.c_str(),
                    row.solver.c_str(), 100.0 * row.reached / row.count, row.mean_ms, row.median_ms, row.p99_ms,
                    row.max_ms, row.cpu_mean_ms);
        std::fflush(stdout);
      }
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ftforce_bench_ik: error: %s\n", error.what());
    return 2;
  }
}
