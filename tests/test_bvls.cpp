// tests/test_bvls.cpp -- tests of the bounded least-squares solver (ftforce/bvls.hpp).
//
// Covers: optimality against exhaustive enumeration of active sets, an
// independently recomputed KKT certificate, warm starts, degenerate and
// cycling-prone problems, invalid input, and the real-time contract (zero heap
// allocations, checked both by counting global operator new / malloc and by
// Eigen's EIGEN_RUNTIME_NO_MALLOC guard).
//
// Environment: FTFORCE_SEED (default 20240611) and FTFORCE_CASES (default 4000,
// the number of brute-force cases; other random tests scale from it).  The
// comparison with the reference factorisations (BvlsReference) runs 10^5 cases
// times FTFORCE_CASES_SCALE (tests/support/random.hpp), or FTFORCE_CASES.
//
// This translation unit compiles Eigen with EIGEN_RUNTIME_NO_MALLOC and with an
// eigen_assert that stays active under NDEBUG: malloc-guard hits are counted,
// other Eigen assertions abort (or, under NDEBUG, are counted and checked by
// the tests that run the TU-local instantiation).  The solver is instantiated here with a
// private tag (detail::solve_impl<CheckedTag>) so the guard covers its code; the
// public solve()/solve_box() are the library's instantiation from src/bvls.cpp.

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

// All tests of the project link into one executable, so the replacement
// allocation functions below are global to it; other tests that want to count
// allocations can declare these counters extern instead of replacing again.
namespace bvls_test {
std::atomic<long> g_eigen_malloc_violations{0};  // Eigen malloc-guard hits
std::atomic<long> g_eigen_other_failures{0};     // other Eigen assertions (NDEBUG builds)

// Behaves like Eigen's default assertion for everything but the malloc guard
// (aborts unless NDEBUG; under NDEBUG it only counts), so that Eigen code
// shared with other translation units of the test executable behaves as usual.
void eigen_assert_failed(const char* expr, const char* file, int line) noexcept {
  if (std::strstr(expr, "heap allocation is forbidden") != nullptr) {
    g_eigen_malloc_violations.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  g_eigen_other_failures.fetch_add(1, std::memory_order_relaxed);
  std::fprintf(stderr, "Eigen assertion failed: %s at %s:%d\n", expr, file, line);
#ifndef NDEBUG
  std::abort();
#endif
}

}  // namespace bvls_test

#ifndef EIGEN_RUNTIME_NO_MALLOC  // may come from the build (FTFORCE_EIGEN_NO_MALLOC)
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#define eigen_assert(x) ((x) ? static_cast<void>(0) : ::bvls_test::eigen_assert_failed(#x, __FILE__, __LINE__))

#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 false positives inside Eigen 3.4's blocked Householder code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "ftforce/bvls.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "support/random.hpp"  // ftforce::test::cases (FTFORCE_CASES_SCALE)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

// The counting allocation functions of the whole test executable (the allocation tests
// here and in test_realtime.cpp read ftforce::heap::calls).
#define FTFORCE_DEFINE_COUNTING_HEAP
#include "counting_heap.hpp"

namespace {

using namespace ftforce::bvls;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTestTol = 1e-9;  // relative tolerance of every assertion on the solution

struct CheckedTag {};  // instantiation compiled in this TU, under the malloc guard

// ------------------------------------------------------------ environment ----
std::uint64_t env_seed() {
  const char* s = std::getenv("FTFORCE_SEED");
  return s != nullptr ? std::strtoull(s, nullptr, 10) : 20240611ULL;
}
int env_cases() {
  const char* s = std::getenv("FTFORCE_CASES");
  const long v = s != nullptr ? std::strtol(s, nullptr, 10) : 4000L;
  return static_cast<int>(std::clamp(v, 1L, 10000000L));
}

// -------------------------------------------------------------- generator ----
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : eng_(seed) {}
  double normal() { return normal_(eng_); }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(eng_); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(eng_); }
  bool coin(double p) { return uniform(0.0, 1.0) < p; }

 private:
  std::mt19937_64 eng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

struct Case {
  Problem pb;
  Vector x0;  // feasible start
};

// Random problem with n variables and me equality rows (a feasible point is
// built first and f = E x_feas).  Covers rank-deficient C, selector C, duplicated
// columns, zero C, fixed / half-infinite / free variables, redundant E rows, and
// data scales from 1e-2 to 1e2.
Case random_case(Rng& rng, int n, int me) {
  Case c;
  Problem& pb = c.pb;
  int m = rng.integer(1, std::min(kMaxRows, n + 4));
  const double kind = rng.uniform(0.0, 1.0);
  if (kind < 0.25) {  // dense
    pb.C.resize(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) pb.C(i, j) = rng.normal();
  } else if (kind < 0.55) {  // random rank, usually deficient
    const int r = rng.integer(0, std::min(m, n));
    MatrixXd u(m, r), v(r, n);
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < r; ++k) u(i, k) = rng.normal();
    for (int k = 0; k < r; ++k)
      for (int j = 0; j < n; ++j) v(k, j) = rng.normal();
    pb.C = u * v;
  } else if (kind < 0.75) {  // selects a subset of the variables
    std::vector<int> sel;
    for (int j = 0; j < n; ++j)
      if (rng.coin(0.5)) sel.push_back(j);
    if (sel.empty()) sel.push_back(rng.integer(0, n - 1));
    m = std::min<int>(kMaxRows, static_cast<int>(sel.size()) + rng.integer(0, 1));
    pb.C.setZero(m, n);
    for (std::size_t k = 0; k < sel.size() && static_cast<int>(k) < m; ++k) {
      const double w = rng.uniform(0.5, 2.0);
      pb.C(static_cast<Eigen::Index>(k), sel[k]) = rng.coin(0.5) ? w : -w;
    }
  } else if (kind < 0.92) {  // duplicated / negated columns (ties)
    pb.C.resize(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) pb.C(i, j) = rng.normal();
    for (int j = 1; j < n; ++j) {
      if (!rng.coin(0.4)) continue;
      const double sign = rng.coin(0.5) ? 1.0 : -1.0;
      pb.C.col(j) = sign * pb.C.col(rng.integer(0, j - 1));
    }
  } else {
    pb.C.setZero(m, n);
  }
  const double c_scale = std::pow(10.0, rng.uniform(-2.0, 2.0));
  const double d_scale = std::pow(10.0, rng.uniform(-2.0, 2.0));
  const double s_x = d_scale / c_scale;  // natural magnitude of x
  pb.C *= c_scale;
  pb.d.resize(m);
  if (rng.coin(0.5)) {
    for (int i = 0; i < m; ++i) pb.d[i] = d_scale * rng.normal();
  } else {
    Vector xt(n);
    for (int j = 0; j < n; ++j) xt[j] = s_x * rng.normal();
    pb.d = pb.C * xt;
    for (int i = 0; i < m; ++i) pb.d[i] += 0.1 * d_scale * rng.normal();
  }

  pb.lo.resize(n);
  pb.hi.resize(n);
  c.x0.resize(n);
  for (int j = 0; j < n; ++j) {
    const double b = rng.uniform(0.0, 1.0);
    double l, h;
    if (b < 0.40) {
      l = s_x * rng.normal();
      h = l + s_x * rng.uniform(0.0, 2.0);
    } else if (b < 0.50) {
      l = h = s_x * rng.normal();
    } else if (b < 0.65) {
      l = s_x * rng.normal();
      h = kInf;
    } else if (b < 0.80) {
      l = -kInf;
      h = s_x * rng.normal();
    } else {
      l = -kInf;
      h = kInf;
    }
    pb.lo[j] = l;
    pb.hi[j] = h;
    // feasible point, often on a bound
    double x;
    if (std::isfinite(l) && std::isfinite(h)) {
      const double t = rng.uniform(0.0, 1.0);
      x = t < 0.2 ? l : (t < 0.4 ? h : rng.uniform(l, h));
    } else if (std::isfinite(l)) {
      x = rng.coin(0.4) ? l : l + s_x * std::abs(rng.normal());
    } else if (std::isfinite(h)) {
      x = rng.coin(0.4) ? h : h - s_x * std::abs(rng.normal());
    } else {
      x = s_x * rng.normal();
    }
    c.x0[j] = std::min(std::max(x, l), h);
  }

  pb.E.resize(me, n);
  for (int i = 0; i < me; ++i)
    for (int j = 0; j < n; ++j) {
      if (rng.coin(0.3)) {
        pb.E(i, j) = 0.0;
        continue;
      }
      const double v = rng.normal();
      pb.E(i, j) = v * std::pow(10.0, rng.uniform(-1, 1));
    }
  if (me >= 2 && rng.coin(0.25)) pb.E.row(me - 1) = pb.E.row(0) - 2.0 * pb.E.row(1);  // redundant row
  pb.f.resize(me);
  if (me > 0) pb.f = pb.E * c.x0;
  return c;
}

// Integer data on {0,1}-type boxes: many exact ties and degenerate vertices.
Case degenerate_case(Rng& rng, int n, int me) {
  Case c;
  Problem& pb = c.pb;
  const int m = rng.integer(1, std::min(kMaxRows, n));
  pb.C.resize(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) pb.C(i, j) = static_cast<double>(rng.integer(-1, 1));
  pb.d.resize(m);
  for (int i = 0; i < m; ++i) pb.d[i] = static_cast<double>(rng.integer(-2, 2));
  pb.lo.resize(n);
  pb.hi.resize(n);
  c.x0.resize(n);
  for (int j = 0; j < n; ++j) {
    pb.lo[j] = rng.coin(0.8) ? 0.0 : -1.0;
    pb.hi[j] = rng.coin(0.9) ? 1.0 : pb.lo[j];
    c.x0[j] = rng.coin(0.5) ? pb.lo[j] : pb.hi[j];  // a vertex
  }
  pb.E.resize(me, n);
  for (int i = 0; i < me; ++i)
    for (int j = 0; j < n; ++j) pb.E(i, j) = static_cast<double>(rng.integer(-1, 1));
  pb.f.resize(me);
  if (me > 0) pb.f = pb.E * c.x0;
  return c;
}

// ------------------------------------------------------------ references ----
struct Scales {
  double c_norm, d_norm, x_scale, g_scale, obj_scale, e_scale;
};

Scales scales_of(const Problem& pb, const Vector& x) {
  Scales s{};
  s.c_norm = pb.C.norm();
  s.d_norm = pb.d.norm();
  double xm = x.size() > 0 ? x.lpNorm<Eigen::Infinity>() : 0.0;
  for (Eigen::Index j = 0; j < pb.lo.size(); ++j) {
    if (std::isfinite(pb.lo[j])) xm = std::max(xm, std::abs(pb.lo[j]));
    if (std::isfinite(pb.hi[j])) xm = std::max(xm, std::abs(pb.hi[j]));
  }
  if (s.c_norm > 0) xm = std::max(xm, s.d_norm / s.c_norm);
  s.x_scale = std::max(xm, 1e-300);
  const double x2 = x.size() > 0 ? x.norm() : 0.0;
  s.g_scale = std::max(s.c_norm * (s.c_norm * std::max(x2, xm) + s.d_norm), 1e-300);
  const double t = s.d_norm + s.c_norm * std::max(x2, xm);
  s.obj_scale = std::max(0.5 * t * t, 1e-300);
  double e = 0.0;
  for (Eigen::Index i = 0; i < pb.E.rows(); ++i) e = std::max(e, pb.E.row(i).lpNorm<1>() * xm + std::abs(pb.f[i]));
  s.e_scale = std::max(e, 1e-300);
  return s;
}

// Exhaustive reference: every variable lower / upper / free (3^n), on the free
// set the equality-constrained least-squares problem is solved for its
// minimum-norm solution with dynamic-size JacobiSVD (independent of the
// solver's QR code); the best feasible objective wins.  The minimum-norm
// representative is always feasible for the assignment of a minimal face of
// the optimal set, so the minimum over assignments is the optimum.
struct Enumerated {
  bool found = false;
  double objective = kInf;
  VectorXd x;
};

Enumerated enumerate_optimum(const Problem& pb) {
  const int n = static_cast<int>(pb.C.cols());
  const int me = static_cast<int>(pb.E.rows());
  const MatrixXd C = pb.C;
  const VectorXd d = pb.d, lo = pb.lo, hi = pb.hi;
  const MatrixXd E = me > 0 ? MatrixXd(pb.E) : MatrixXd(0, n);
  const VectorXd f = pb.f;
  const Scales s = scales_of(pb, Vector::Zero(n));
  const double tol_b = 1e-9 * s.x_scale;
  const double tol_e = 1e-9 * s.e_scale;
  const double rank_c = 1e-10 * s.c_norm;
  const double rank_e = 1e-10 * std::max(E.norm(), 1e-300);

  std::vector<std::vector<int>> choices(static_cast<std::size_t>(n));  // 0 free, 1 lower, 2 upper
  for (int j = 0; j < n; ++j) {
    auto& ch = choices[static_cast<std::size_t>(j)];
    if (lo[j] == hi[j]) {
      ch.push_back(1);
      continue;
    }
    ch.push_back(0);
    if (std::isfinite(lo[j])) ch.push_back(1);
    if (std::isfinite(hi[j])) ch.push_back(2);
  }
  Enumerated best;
  std::vector<std::size_t> pos(static_cast<std::size_t>(n), 0);
  std::vector<int> free_idx;
  while (true) {
    VectorXd x = VectorXd::Zero(n);
    free_idx.clear();
    for (int j = 0; j < n; ++j) {
      const int ch = choices[static_cast<std::size_t>(j)][pos[static_cast<std::size_t>(j)]];
      if (ch == 0) free_idx.push_back(j);
      if (ch == 1) x[j] = lo[j];
      if (ch == 2) x[j] = hi[j];
    }
    const int nf = static_cast<int>(free_idx.size());
    bool ok = true;
    if (nf > 0) {
      MatrixXd cf(C.rows(), nf), ef(me, nf);
      for (int k = 0; k < nf; ++k) {
        cf.col(k) = C.col(free_idx[static_cast<std::size_t>(k)]);
        if (me > 0) ef.col(k) = E.col(free_idx[static_cast<std::size_t>(k)]);
      }
      const VectorXd b = d - C * x;
      VectorXd xp = VectorXd::Zero(nf);
      MatrixXd z = MatrixXd::Identity(nf, nf);
      if (me > 0) {
        const VectorXd e = f - E * x;
        Eigen::JacobiSVD<MatrixXd> svd(ef, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const double smax = svd.singularValues().size() > 0 ? svd.singularValues()[0] : 0.0;
        svd.setThreshold(smax > rank_e ? rank_e / smax : 1.0);
        const int re = smax > rank_e ? static_cast<int>(svd.rank()) : 0;
        if (re > 0) xp = svd.solve(e);
        ok = (ef * xp - e).lpNorm<Eigen::Infinity>() <= tol_e;
        z = svd.matrixV().rightCols(nf - re);
      }
      if (ok && z.cols() > 0 && C.rows() > 0) {
        const MatrixXd a = cf * z;
        Eigen::JacobiSVD<MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
        const double smax = svd.singularValues().size() > 0 ? svd.singularValues()[0] : 0.0;
        if (smax > rank_c) {
          svd.setThreshold(rank_c / smax);
          xp += z * svd.solve(b - cf * xp);
        }
      }
      for (int k = 0; ok && k < nf; ++k) {
        const int j = free_idx[static_cast<std::size_t>(k)];
        x[j] = xp[k];
        ok = x[j] >= lo[j] - tol_b && x[j] <= hi[j] + tol_b;
      }
    } else if (me > 0) {
      ok = (E * x - f).lpNorm<Eigen::Infinity>() <= tol_e;
    }
    if (ok) {
      const double obj = 0.5 * (C * x - d).squaredNorm();
      if (obj < best.objective) {
        best.found = true;
        best.objective = obj;
        best.x = x;
      }
    }
    int j = 0;
    for (; j < n; ++j) {
      auto& pj = pos[static_cast<std::size_t>(j)];
      if (++pj < choices[static_cast<std::size_t>(j)].size()) break;
      pj = 0;
    }
    if (j == n) break;
  }
  return best;
}

// Independent KKT certificate from the returned x, lambda, mu: stationarity
// g = E^T lambda + mu, sign conditions, complementarity (held variables sit
// exactly on their bound), feasibility, and agreement of the self-reported
// diagnostics.  Returns an empty string when it holds.
std::string kkt_failure(const Problem& pb, const Result& res, double tol = kTestTol) {
  const Eigen::Index n = pb.C.cols();
  if (res.x.size() != n || res.multipliers.size() != n || res.lambda.size() != pb.E.rows())
    return "result sizes";
  const Scales s = scales_of(pb, res.x);
  const VectorXd x = res.x;
  const VectorXd r = MatrixXd(pb.C) * x - VectorXd(pb.d);
  const VectorXd g = MatrixXd(pb.C).transpose() * r;
  VectorXd stat = g - VectorXd(res.multipliers);
  if (pb.E.rows() > 0) stat -= MatrixXd(pb.E).transpose() * VectorXd(res.lambda);
  char buf[256];
  if (n > 0 && stat.lpNorm<Eigen::Infinity>() > tol * s.g_scale) {
    std::snprintf(buf, sizeof buf, "stationarity %.3e > %.3e", stat.lpNorm<Eigen::Infinity>(), tol * s.g_scale);
    return buf;
  }
  const double tol_b = tol * s.x_scale;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Bound b = res.active[static_cast<std::size_t>(j)];
    const double mu = res.multipliers[j];
    if (x[j] < pb.lo[j] - tol_b || x[j] > pb.hi[j] + tol_b) return "bounds violated at " + std::to_string(j);
    switch (b) {
      case Bound::Free:
        if (mu != 0.0) return "free variable with nonzero multiplier";
        break;
      case Bound::Lower:
        if (x[j] != pb.lo[j]) return "held at lower but not on it";
        if (mu < -tol * s.g_scale) return "wrong sign at lower bound " + std::to_string(j);
        break;
      case Bound::Upper:
        if (x[j] != pb.hi[j]) return "held at upper but not on it";
        if (mu > tol * s.g_scale) return "wrong sign at upper bound " + std::to_string(j);
        break;
      case Bound::Fixed:
        if (pb.lo[j] != pb.hi[j] || x[j] != pb.lo[j]) return "bad fixed variable";
        break;
      default:
        return "bad bound value";
    }
  }
  if (pb.E.rows() > 0 && (MatrixXd(pb.E) * x - VectorXd(pb.f)).lpNorm<Eigen::Infinity>() > tol * s.e_scale)
    return "equality residual";
  if (std::abs(res.objective - 0.5 * r.squaredNorm()) > 1e-12 * s.obj_scale) return "objective inconsistent";
  if (!(res.stationarity <= tol * s.g_scale)) return "reported stationarity";
  if (!(res.sign_violation <= tol * s.g_scale)) return "reported sign violation";
  if (!(res.bound_violation <= tol_b)) return "reported bound violation";
  if (pb.E.rows() > 0 && !(res.equality_residual <= tol * s.e_scale)) return "reported equality residual";
  return {};
}

int random_n_small(Rng& rng) {
  // Weighted towards n <= 6 so that 3^n enumeration stays cheap.
  static constexpr int kWeights[8] = {3, 4, 5, 6, 6, 5, 3, 2};
  int total = 0;
  for (int w : kWeights) total += w;
  int t = rng.integer(0, total - 1);
  for (int i = 0; i < 8; ++i) {
    if (t < kWeights[i]) return i + 1;
    t -= kWeights[i];
  }
  return 8;
}

int random_me(Rng& rng, int n) {
  if (rng.coin(0.45)) return 0;
  return rng.integer(1, std::min(3, n));
}

Status solve_case(const Case& c, bool use_box, Workspace& ws, Result& res, const Bound* warm = nullptr) {
  if (use_box && c.pb.E.rows() == 0) return solve_box(c.pb, warm, ws, res);
  return solve(c.pb, c.x0, warm, ws, res);
}

// ============================================================== tests ====

TEST(BvlsRandom, MatchesExhaustiveEnumerationAndKkt) {
  const std::uint64_t seed = env_seed();
  const int cases = env_cases();
  Rng rng(seed);
  auto ws = std::make_unique<Workspace>();
  Result res;
  int checked = 0, with_eq = 0, rank_deficient = 0;
  for (int k = 0; k < cases; ++k) {
    const int n = random_n_small(rng);
    const int me = random_me(rng, n);
    const Case c = random_case(rng, n, me);
    const bool use_box = me == 0 && rng.coin(0.5);
    solve_case(c, use_box, *ws, res);
    const Enumerated ref = enumerate_optimum(c.pb);
    SCOPED_TRACE("seed " + std::to_string(seed) + " case " + std::to_string(k) + " n " + std::to_string(n) +
                 " me " + std::to_string(me));
    ASSERT_TRUE(ref.found);
    ASSERT_EQ(res.status, Status::Optimal) << to_string(res.status);
    Vector xmax = res.x.cwiseAbs().cwiseMax(Vector(ref.x.cwiseAbs()));
    const Scales s = scales_of(c.pb, xmax);
    EXPECT_NEAR(res.objective, ref.objective, kTestTol * s.obj_scale);
    const std::string kkt = kkt_failure(c.pb, res);
    EXPECT_TRUE(kkt.empty()) << kkt;
    ++checked;
    with_eq += me > 0;
    Eigen::FullPivLU<MatrixXd> lu(MatrixXd(c.pb.C));
    rank_deficient += lu.rank() < n;
  }
  RecordProperty("cases", checked);
  std::printf("[bvls] brute force: %d cases (%d with equalities, %d rank-deficient C), seed %llu\n", checked,
              with_eq, rank_deficient, static_cast<unsigned long long>(seed));
  EXPECT_GT(with_eq, cases / 4);
  EXPECT_GT(rank_deficient, cases / 4);
}

TEST(BvlsRandom, KktCertificateUpToSixteenVariables) {
  const std::uint64_t seed = env_seed() + 1;
  const int cases = 4 * env_cases();
  Rng rng(seed);
  auto ws = std::make_unique<Workspace>();
  Result res;
  long iterations = 0;
  int max_iterations = 0;
  for (int k = 0; k < cases; ++k) {
    const int n = rng.integer(1, kMaxVariables);
    const int me = rng.coin(0.4) ? 0 : rng.integer(1, std::min(kMaxEqualities, n));
    const Case c = random_case(rng, n, me);
    solve_case(c, me == 0 && rng.coin(0.5), *ws, res);
    SCOPED_TRACE("seed " + std::to_string(seed) + " case " + std::to_string(k));
    ASSERT_EQ(res.status, Status::Optimal) << to_string(res.status);
    const std::string kkt = kkt_failure(c.pb, res);
    ASSERT_TRUE(kkt.empty()) << kkt;
    iterations += res.iterations;
    max_iterations = std::max(max_iterations, res.iterations);
  }
  std::printf("[bvls] kkt: %d cases, mean %.2f / max %d iterations\n", cases,
              static_cast<double>(iterations) / cases, max_iterations);
}

TEST(BvlsRandom, ScaleInvariance) {
  // Scaling C by a and d by b scales x by b/a and the objective by b^2; the
  // relative tolerances must make the same decisions.
  Rng rng(env_seed() + 2);
  auto ws = std::make_unique<Workspace>();
  Result r1, r2;
  for (int k = 0; k < 300; ++k) {
    const int n = rng.integer(1, 10);
    const int me = random_me(rng, n);
    Case c = random_case(rng, n, me);
    solve(c.pb, c.x0, nullptr, *ws, r1);
    const double a = 1e-5, b = 1e4;
    Case s = c;
    s.pb.C *= a;
    s.pb.d *= b;
    for (int j = 0; j < n; ++j) {
      s.pb.lo[j] *= b / a;
      s.pb.hi[j] *= b / a;
    }
    s.x0 *= b / a;
    s.pb.f *= b / a;
    solve(s.pb, s.x0, nullptr, *ws, r2);
    ASSERT_EQ(r1.status, Status::Optimal);
    ASSERT_EQ(r2.status, Status::Optimal);
    const Scales sc = scales_of(c.pb, r1.x);
    EXPECT_NEAR(r2.objective / (b * b), r1.objective, kTestTol * sc.obj_scale) << "case " << k;
    EXPECT_TRUE(kkt_failure(s.pb, r2).empty()) << kkt_failure(s.pb, r2);
  }
}

TEST(BvlsWarmStart, SameAndPerturbedProblems) {
  Rng rng(env_seed() + 3);
  auto ws = std::make_unique<Workspace>();
  Result cold, warm, cold2, warm2, wrong;
  const int cases = std::max(200, env_cases() / 2);
  long cold_total = 0, warm_total = 0;
  int same_one_iteration = 0, perturbed_fewer = 0, perturbed_more = 0;
  for (int k = 0; k < cases; ++k) {
    const int n = rng.integer(1, kMaxVariables);
    const int me = rng.coin(0.5) ? 0 : rng.integer(1, std::min(3, n));
    Case c = random_case(rng, n, me);
    const bool box = me == 0 && rng.coin(0.5);
    SCOPED_TRACE("case " + std::to_string(k));
    ASSERT_EQ(solve_case(c, box, *ws, cold), Status::Optimal);
    const Scales s = scales_of(c.pb, cold.x);

    // Same problem from the optimum and its working set: one certifying pass.
    ASSERT_EQ(solve(c.pb, cold.x, cold.active.data(), *ws, warm), Status::Optimal);
    EXPECT_NEAR(warm.objective, cold.objective, 1e-12 * s.obj_scale);
    EXPECT_LE(warm.iterations, cold.iterations);
    same_one_iteration += warm.iterations == 1;

    // Perturbed data (E, f and bounds unchanged, so the old x stays feasible).
    Case p = c;
    for (Eigen::Index i = 0; i < p.pb.d.size(); ++i) p.pb.d[i] += 1e-3 * (s.d_norm + 1e-300) * rng.normal();
    if (rng.coin(0.5) && s.c_norm > 0.0) p.pb.C += 1e-3 * (s.c_norm + 1e-300) * Matrix::Random(p.pb.C.rows(), n);
    ASSERT_EQ(solve_case(p, box, *ws, cold2), Status::Optimal);
    ASSERT_EQ(solve(p.pb, cold.x, cold.active.data(), *ws, warm2), Status::Optimal);
    const Scales s2 = scales_of(p.pb, cold2.x.cwiseAbs().cwiseMax(warm2.x.cwiseAbs()));
    EXPECT_NEAR(warm2.objective, cold2.objective, kTestTol * s2.obj_scale);
    EXPECT_TRUE(kkt_failure(p.pb, warm2).empty()) << kkt_failure(p.pb, warm2);
    cold_total += cold2.iterations;
    warm_total += warm2.iterations;
    perturbed_fewer += warm2.iterations < cold2.iterations;
    perturbed_more += warm2.iterations > cold2.iterations;

    // A wrong (random, partly out-of-range) warm start still reaches the optimum.
    std::array<Bound, kMaxVariables> junk{};
    for (auto& b : junk) b = static_cast<Bound>(rng.integer(0, 5));
    ASSERT_EQ(solve_case(p, box, *ws, wrong, junk.data()), Status::Optimal);
    EXPECT_NEAR(wrong.objective, cold2.objective, kTestTol * s2.obj_scale);
    EXPECT_TRUE(kkt_failure(p.pb, wrong).empty()) << kkt_failure(p.pb, wrong);
  }
  std::printf("[bvls] warm start: %d cases; same problem solved in 1 iteration %d times; perturbed: cold %ld vs "
              "warm %ld iterations, warm fewer in %d, more in %d cases\n",
              cases, same_one_iteration, cold_total, warm_total, perturbed_fewer, perturbed_more);
  EXPECT_EQ(same_one_iteration, cases);
  // Per case "never more" does not hold for any active-set method (a cold start
  // from 0 can be lucky); demand a clear gain overall and rare losses.
  EXPECT_LT(2 * warm_total, cold_total);
  EXPECT_GT(2 * perturbed_fewer, cases);
  EXPECT_LT(10 * perturbed_more, cases);
}

TEST(BvlsDegenerate, AllVariablesFixed) {
  Problem pb;
  const int n = 5;
  pb.C = Matrix::Random(4, n);
  pb.d = RowVector::Random(4);
  pb.lo = Vector::LinSpaced(n, -1.0, 1.0);
  pb.hi = pb.lo;
  pb.E.resize(1, n);
  pb.E.setOnes();
  pb.f.resize(1);
  pb.f[0] = pb.lo.sum();  // redundant equality given the fixed variables
  auto ws = std::make_unique<Workspace>();
  Result res;
  ASSERT_EQ(solve(pb, pb.lo, nullptr, *ws, res), Status::Optimal);
  EXPECT_EQ(res.iterations, 1);
  for (int j = 0; j < n; ++j) {
    EXPECT_EQ(res.active[static_cast<std::size_t>(j)], Bound::Fixed);
    EXPECT_EQ(res.x[j], pb.lo[j]);
  }
  EXPECT_NEAR(res.objective, 0.5 * (pb.C * pb.lo - pb.d).squaredNorm(), 1e-14);
  EXPECT_TRUE(kkt_failure(pb, res).empty()) << kkt_failure(pb, res);
  pb.E.resize(0, 0);
  pb.f.resize(0);
  ASSERT_EQ(solve_box(pb, nullptr, *ws, res), Status::Optimal);
  EXPECT_EQ(res.x, pb.lo);
}

TEST(BvlsDegenerate, ZeroMatrixAndNoRows) {
  Problem pb;
  const int n = 6;
  pb.C.setZero(3, n);
  pb.d = RowVector::Constant(3, 2.0);
  pb.lo = Vector::Constant(n, -1.0);
  pb.hi = Vector::Constant(n, 1.0);
  auto ws = std::make_unique<Workspace>();
  Result res;
  ASSERT_EQ(solve_box(pb, nullptr, *ws, res), Status::Optimal);
  EXPECT_EQ(res.iterations, 1);
  EXPECT_DOUBLE_EQ(res.objective, 6.0);
  EXPECT_EQ(res.x, Vector::Zero(n));
  // m == 0: nothing to minimise; the start is optimal.
  pb.C.resize(0, n);
  pb.d.resize(0);
  Vector x0 = Vector::Constant(n, 0.5);
  ASSERT_EQ(solve(pb, x0, nullptr, *ws, res), Status::Optimal);
  EXPECT_EQ(res.x, x0);
  EXPECT_EQ(res.objective, 0.0);
  // n == 0 is a valid, trivial problem.
  pb.C.resize(2, 0);
  pb.d = RowVector::Constant(2, 1.0);
  pb.lo.resize(0);
  pb.hi.resize(0);
  ASSERT_EQ(solve_box(pb, nullptr, *ws, res), Status::Optimal);
  EXPECT_DOUBLE_EQ(res.objective, 1.0);
}

TEST(BvlsDegenerate, InfiniteBoundsGiveMinimumNormLeastSquares) {
  Rng rng(env_seed() + 4);
  auto ws = std::make_unique<Workspace>();
  Result res;
  for (int k = 0; k < 200; ++k) {
    const int n = rng.integer(1, kMaxVariables), m = rng.integer(1, kMaxRows);
    const int r = rng.integer(0, std::min(m, n));
    Problem pb;
    pb.C = Matrix(MatrixXd::Random(m, r) * MatrixXd::Random(r, n));
    pb.d = RowVector::Random(m);
    pb.lo = Vector::Constant(n, -kInf);
    pb.hi = Vector::Constant(n, kInf);
    ASSERT_EQ(solve_box(pb, nullptr, *ws, res), Status::Optimal);
    const MatrixXd cd = pb.C;
    Eigen::JacobiSVD<MatrixXd> svd(cd, Eigen::ComputeThinU | Eigen::ComputeThinV);
    svd.setThreshold(1e-10);
    const VectorXd x_ls = svd.solve(VectorXd(pb.d));
    const double obj_ls = 0.5 * (cd * x_ls - VectorXd(pb.d)).squaredNorm();
    const Scales s = scales_of(pb, res.x);
    EXPECT_NEAR(res.objective, obj_ls, kTestTol * s.obj_scale);
    // Started at 0 with a minimum-norm step, the iterate is the pseudo-inverse solution.
    EXPECT_LE((VectorXd(res.x) - x_ls).norm(), 1e-8 * (1.0 + x_ls.norm())) << "case " << k << " rank " << r;
    EXPECT_EQ(res.iterations, 1);
  }
}

TEST(BvlsDegenerate, CyclingProneProblemsTerminate) {
  Rng rng(env_seed() + 5);
  auto ws = std::make_unique<Workspace>();
  Result res;
  const int cases = std::max(500, env_cases() / 2);
  long degenerate = 0, bland = 0;
  int max_degenerate = 0, compared = 0;
  for (int k = 0; k < cases; ++k) {
    const int n = rng.integer(2, kMaxVariables);
    const int me = rng.integer(0, std::min(4, n - 1));
    const Case c = degenerate_case(rng, n, me);
    // Half of the cases without a warm start (every variable starts held), half
    // with a random one.
    std::array<Bound, kMaxVariables> warm{};
    for (auto& b : warm) b = static_cast<Bound>(rng.integer(0, 2));
    const Status st = solve(c.pb, c.x0, (k % 2) != 0 ? warm.data() : nullptr, *ws, res);
    SCOPED_TRACE("case " + std::to_string(k));
    ASSERT_EQ(st, Status::Optimal);
    ASSERT_LE(res.iterations, default_max_iterations(n, me));
    EXPECT_TRUE(kkt_failure(c.pb, res).empty()) << kkt_failure(c.pb, res);
    degenerate += res.degenerate_iterations;
    bland += res.bland_iterations;
    max_degenerate = std::max(max_degenerate, res.degenerate_iterations);
    if (n <= 7) {  // keeps 3^n enumeration cheap, also under sanitizers
      const Enumerated ref = enumerate_optimum(c.pb);
      ASSERT_TRUE(ref.found);
      EXPECT_NEAR(res.objective, ref.objective, kTestTol * scales_of(c.pb, res.x).obj_scale);
      ++compared;
    }
  }
  std::printf("[bvls] degenerate: %d cases (%d enumerated), %ld zero-length steps (max %d in one solve), %ld "
              "iterations under Bland's rule\n",
              cases, compared, degenerate, max_degenerate, bland);
  // The problems really are degenerate and the anti-cycling path was exercised.
  EXPECT_GT(degenerate, cases / 10);
  EXPECT_GT(bland, 0);
}

TEST(BvlsDegenerate, IdenticalColumnsTies) {
  // Sixteen identical columns: every multiplier and every ratio ties.
  Problem pb;
  const int n = kMaxVariables;
  pb.C = Matrix::Ones(1, n);
  pb.d = RowVector::Constant(1, 3.0);
  pb.lo = Vector::Zero(n);
  pb.hi = Vector::Ones(n);
  pb.E.resize(1, n);
  for (int j = 0; j < n; ++j) pb.E(0, j) = (j % 2 == 0) ? 1.0 : -1.0;  // balance even and odd
  pb.f = EqVector::Zero(1);
  auto ws = std::make_unique<Workspace>();
  Result res;
  ASSERT_EQ(solve(pb, Vector::Zero(n), nullptr, *ws, res), Status::Optimal);
  EXPECT_NEAR(res.objective, 0.0, 1e-20);
  EXPECT_TRUE(kkt_failure(pb, res).empty()) << kkt_failure(pb, res);
  pb.d[0] = 20.0;  // beyond reach: all at upper bound, sum 16
  ASSERT_EQ(solve(pb, Vector::Zero(n), nullptr, *ws, res), Status::Optimal);
  EXPECT_NEAR(res.objective, 0.5 * 16.0, 1e-12);
  EXPECT_TRUE(kkt_failure(pb, res).empty()) << kkt_failure(pb, res);
}

TEST(BvlsDegenerate, IterationCapReturnsFeasibleIterate) {
  Problem pb;
  pb.C = Matrix::Identity(2, 2);
  pb.d = RowVector::Constant(2, 2.0);
  pb.lo = Vector::Zero(2);
  pb.hi = Vector::Ones(2);
  auto ws = std::make_unique<Workspace>();
  Result res;
  // Both start held at 0 with wrong-sign multipliers: needs releases and steps.
  ASSERT_EQ(solve_box(pb, nullptr, *ws, res, 1), Status::IterationLimit);
  EXPECT_EQ(res.iterations, 1);
  EXPECT_EQ(res.bound_violation, 0.0);
  EXPECT_TRUE((res.x.array() >= 0.0).all() && (res.x.array() <= 1.0).all());
  EXPECT_LE(res.objective, 4.0);
  ASSERT_EQ(solve_box(pb, nullptr, *ws, res, 0), Status::IterationLimit);
  EXPECT_EQ(res.iterations, 0);
  EXPECT_EQ(res.x, Vector::Zero(2));
  // Resuming from the capped result converges.
  Result first;
  solve_box(pb, nullptr, *ws, first, 2);
  ASSERT_EQ(solve(pb, first.x, first.active.data(), *ws, res), Status::Optimal);
  EXPECT_EQ(res.x, Vector::Ones(2));
  EXPECT_DOUBLE_EQ(res.objective, 1.0);
  // Random problems under a cap of 1 still return feasible points.
  Rng rng(env_seed() + 6);
  for (int k = 0; k < 300; ++k) {
    const int n = rng.integer(1, kMaxVariables);
    const int me = random_me(rng, n);
    const Case c = random_case(rng, n, me);
    const Status st = solve(c.pb, c.x0, nullptr, *ws, res, 1);
    ASSERT_TRUE(st == Status::Optimal || st == Status::IterationLimit);
    const Scales s = scales_of(c.pb, res.x);
    EXPECT_LE(res.bound_violation, kTestTol * s.x_scale);
    if (me > 0) {
      EXPECT_LE(res.equality_residual, kTestTol * s.e_scale);
    }
  }
}

TEST(BvlsInvalid, RejectsBadInputWithoutCrashing) {
  Problem good;
  good.C = Matrix::Identity(3, 3);
  good.d = RowVector::Ones(3);
  good.lo = Vector::Zero(3);
  good.hi = Vector::Constant(3, 2.0);
  good.E = EqMatrix::Ones(1, 3);
  good.f = EqVector::Constant(1, 1.5);
  const Vector x0 = Vector::Constant(3, 0.5);
  auto ws = std::make_unique<Workspace>();
  Result res;
  ASSERT_EQ(solve(good, x0, nullptr, *ws, res), Status::Optimal);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  auto expect = [&](const Problem& pb, const Vector& x, Status want, const char* what) {
    EXPECT_EQ(solve(pb, x, nullptr, *ws, res), want) << what;
    EXPECT_EQ(res.status, want) << what;
    EXPECT_TRUE(std::isnan(res.objective)) << what;
  };
  Problem pb = good;
  pb.C(1, 2) = nan;
  expect(pb, x0, Status::InvalidInput, "NaN in C");
  pb = good;
  pb.C(0, 0) = kInf;
  expect(pb, x0, Status::InvalidInput, "inf in C");
  pb = good;
  pb.d[2] = nan;
  expect(pb, x0, Status::InvalidInput, "NaN in d");
  pb = good;
  pb.lo[1] = nan;
  expect(pb, x0, Status::InvalidInput, "NaN in lo");
  pb = good;
  pb.hi[0] = nan;
  expect(pb, x0, Status::InvalidInput, "NaN in hi");
  pb = good;
  pb.E(0, 1) = nan;
  expect(pb, x0, Status::InvalidInput, "NaN in E");
  pb = good;
  pb.f[0] = nan;
  expect(pb, x0, Status::InvalidInput, "NaN in f");
  pb = good;
  pb.lo[2] = 3.0;
  expect(pb, x0, Status::InvalidInput, "lo > hi");
  pb = good;
  pb.lo[2] = kInf;
  pb.hi[2] = kInf;
  expect(pb, x0, Status::InvalidInput, "lo = +inf");
  pb = good;
  pb.hi[0] = -kInf;
  pb.lo[0] = -kInf;
  expect(pb, x0, Status::InvalidInput, "hi = -inf");
  pb = good;
  pb.d.resize(2);
  expect(pb, x0, Status::InvalidInput, "d size");
  pb = good;
  pb.lo.resize(2);
  expect(pb, x0, Status::InvalidInput, "lo size");
  pb = good;
  pb.E.resize(1, 2);
  expect(pb, x0, Status::InvalidInput, "E cols");
  pb = good;
  pb.f.resize(2);
  expect(pb, x0, Status::InvalidInput, "f size");
  expect(good, Vector::Constant(2, 0.5), Status::InvalidInput, "x0 size");
  Vector xn = x0;
  xn[1] = nan;
  expect(good, xn, Status::InvalidInput, "NaN in x0");

  Vector xb = x0;
  xb[0] = -0.1;
  xb[1] = 1.1;  // still sums to 1.5, but below lo
  expect(good, xb, Status::InfeasibleStart, "x0 below lo");
  EXPECT_NEAR(res.bound_violation, 0.1, 1e-15);
  expect(good, Vector::Constant(3, 0.6), Status::InfeasibleStart, "E x0 != f");
  EXPECT_NEAR(res.equality_residual, 0.3, 1e-12);
  // Within the feasibility tolerance is accepted (and clipped).
  Vector xt = x0;
  xt[0] = -1e-12;
  xt[1] = 1.0 + 1e-12;
  EXPECT_EQ(solve(good, xt, nullptr, *ws, res), Status::Optimal);
  EXPECT_GE(res.x[0], 0.0);

  // solve_box with equality rows, or bad data, is invalid too.
  EXPECT_EQ(solve_box(good, nullptr, *ws, res), Status::InvalidInput);
  pb = good;
  pb.E.resize(0, 0);
  pb.f.resize(0);
  pb.hi.resize(5);
  EXPECT_EQ(solve_box(pb, nullptr, *ws, res), Status::InvalidInput);
  pb.hi = good.hi;
  pb.lo[0] = 5.0;
  EXPECT_EQ(solve_box(pb, nullptr, *ws, res), Status::InvalidInput);
  pb.lo[0] = nan;
  EXPECT_EQ(solve_box(pb, nullptr, *ws, res), Status::InvalidInput);
  pb.lo = good.lo;
  EXPECT_EQ(solve_box(pb, nullptr, *ws, res), Status::Optimal);

  EXPECT_STREQ(to_string(Status::Optimal), "Optimal");
  EXPECT_STREQ(to_string(Status::InfeasibleStart), "InfeasibleStart");
  EXPECT_STREQ(to_string(static_cast<Status>(42)), "Unknown");
}

// A mixed batch exercising every code path (box, equalities, warm starts,
// iteration caps, invalid and infeasible input).
struct Batch {
  std::vector<Case> cases;
  Problem nan_problem;
  Problem box_problem;
  Vector infeasible_x0;  // outside box_problem's bounds
};

Batch make_batch(std::uint64_t seed) {
  Batch b;
  Rng rng(seed);
  for (int k = 0; k < 200; ++k) {
    const int n = rng.integer(1, kMaxVariables);
    const int me = rng.coin(0.5) ? 0 : rng.integer(1, std::min(kMaxEqualities, n));
    b.cases.push_back(k % 5 == 4 ? degenerate_case(rng, n, std::min(me, 3)) : random_case(rng, n, me));
  }
  b.nan_problem = b.cases[0].pb;
  b.nan_problem.C(0, 0) = std::numeric_limits<double>::quiet_NaN();
  b.box_problem.C = Matrix::Identity(2, 2);
  b.box_problem.d = RowVector::Ones(2);
  b.box_problem.lo = Vector::Zero(2);
  b.box_problem.hi = Vector::Ones(2);
  b.infeasible_x0 = Vector::Constant(2, 2.0);
  return b;
}

template <class SolveFn, class BoxFn>
void run_batch(const Batch& b, int solves, Workspace& ws, Result& res, std::array<int, 4>& status_counts,
               SolveFn&& do_solve, BoxFn&& do_box) {
  std::array<Bound, kMaxVariables> warm{};
  for (int i = 0; i < solves; ++i) {
    const Case& c = b.cases[static_cast<std::size_t>(i) % b.cases.size()];
    Status st;
    switch (i % 7) {
      case 0: st = do_solve(c.pb, c.x0, nullptr, ws, res, -1); break;
      case 1:
        st = do_solve(c.pb, c.x0, nullptr, ws, res, -1);
        std::copy(res.active.begin(), res.active.end(), warm.begin());
        st = do_solve(c.pb, res.x, warm.data(), ws, res, -1);
        break;
      case 2: st = c.pb.E.rows() == 0 ? do_box(c.pb, nullptr, ws, res, -1) : do_solve(c.pb, c.x0, nullptr, ws, res, 1); break;
      case 3: st = do_solve(c.pb, c.x0, nullptr, ws, res, 1); break;
      case 4: st = do_solve(b.nan_problem, c.x0, nullptr, ws, res, -1); break;
      case 5: st = do_solve(b.box_problem, b.infeasible_x0, nullptr, ws, res, -1); break;
      default: st = do_box(c.pb, warm.data(), ws, res, -1); break;
    }
    const int s = static_cast<int>(st);
    ++status_counts[static_cast<std::size_t>(s >= 0 ? s : 1 - s)];  // 0 Opt, 1 Limit, 2 Invalid, 3 Infeasible
  }
}

TEST(BvlsRealTime, ZeroHeapAllocationsAcrossTenThousandSolves) {
  const Batch b = make_batch(env_seed() + 7);
  auto ws = std::make_unique<Workspace>();
  auto res = std::make_unique<Result>();
  std::array<int, 4> counts{};

  // The counter must see ordinary allocations, or zero would prove nothing.
  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  {
    int* volatile p = new int(7);
    delete p;
#if FTFORCE_COUNTS_MALLOC
    void* volatile q = std::malloc(32);
    std::free(q);
#endif
  }
  ftforce::heap::counting = false;
  ASSERT_GE(ftforce::heap::calls.load(), FTFORCE_COUNTS_MALLOC ? 2 : 1);

  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  run_batch(b, 10000, *ws, *res, counts,
            [](const Problem& pb, const Vector& x0, const Bound* w, Workspace& s, Result& r, int cap) {
              return solve(pb, x0, w, s, r, cap);
            },
            [](const Problem& pb, const Bound* w, Workspace& s, Result& r, int cap) {
              return solve_box(pb, w, s, r, cap);
            });
  ftforce::heap::counting = false;
  EXPECT_EQ(ftforce::heap::calls.load(), 0);
  std::printf("[bvls] 10000 solves without heap (malloc counted: %s): optimal %d, limit %d, invalid %d, "
              "infeasible %d\n",
              FTFORCE_COUNTS_MALLOC ? "yes" : "no, operator new only", counts[0], counts[1], counts[2], counts[3]);
  EXPECT_GT(counts[0], 3000);
  EXPECT_GT(counts[1], 0);
  EXPECT_GT(counts[2], 0);
  EXPECT_GT(counts[3], 0);
}

TEST(BvlsRealTime, EigenRuntimeNoMallocGuard) {
  const Batch b = make_batch(env_seed() + 8);
  auto ws = std::make_unique<Workspace>();
  auto res = std::make_unique<Result>();
  std::array<int, 4> counts{};

  // The guard is live in this translation unit.
  const long failures_before = bvls_test::g_eigen_other_failures.load();
  bvls_test::g_eigen_malloc_violations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  {
    MatrixXd probe(8, 8);
    probe.setZero();
    asm volatile("" : : "r"(probe.data()) : "memory");
  }
  Eigen::internal::set_is_malloc_allowed(true);
  ASSERT_GE(bvls_test::g_eigen_malloc_violations.load(), 1);

  bvls_test::g_eigen_malloc_violations = 0;
  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  run_batch(b, 3000, *ws, *res, counts,
            [](const Problem& pb, const Vector& x0, const Bound* w, Workspace& s, Result& r, int cap) {
              return detail::solve_impl<CheckedTag>(pb, x0, w, s, r, cap);
            },
            [](const Problem& pb, const Bound* w, Workspace& s, Result& r, int cap) {
              return detail::solve_box_impl<CheckedTag>(pb, w, s, r, cap);
            });
  Eigen::internal::set_is_malloc_allowed(true);
  ftforce::heap::counting = false;
  EXPECT_EQ(bvls_test::g_eigen_malloc_violations.load(), 0);
  EXPECT_EQ(bvls_test::g_eigen_other_failures.load(), failures_before);
  EXPECT_EQ(ftforce::heap::calls.load(), 0);
  EXPECT_GT(counts[0], 900);
}

TEST(BvlsRealTime, CheckedInstantiationAgreesWithLibrary) {
  // The TU-local instantiation runs with Eigen's index assertions enabled; it
  // must reproduce the library's results exactly.
  Rng rng(env_seed() + 9);
  auto ws = std::make_unique<Workspace>();
  Result a, b;
  const long failures_before = bvls_test::g_eigen_other_failures.load();
  for (int k = 0; k < 500; ++k) {
    const int n = rng.integer(1, kMaxVariables);
    const int me = rng.coin(0.5) ? 0 : rng.integer(1, std::min(kMaxEqualities, n));
    const Case c = k % 3 == 0 ? degenerate_case(rng, n, std::min(me, 3)) : random_case(rng, n, me);
    solve(c.pb, c.x0, nullptr, *ws, a);
    detail::solve_impl<CheckedTag>(c.pb, c.x0, nullptr, *ws, b, -1);
    ASSERT_EQ(a.status, b.status);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_NEAR(a.objective, b.objective, 1e-12 * scales_of(c.pb, a.x).obj_scale);
  }
  EXPECT_EQ(bvls_test::g_eigen_other_failures.load(), failures_before);  // no index/size assertion fired
}

TEST(BvlsReference, KernelsAgreeWithReferenceFactorisations) {
  // The library's fixed-size kernels against the previous factorisations
  // (detail::solve_impl<Tag, true>: Eigen's ColPivHouseholderQR, HouseholderQR and a
  // materialised Q), on 10^5 random problems (times FTFORCE_CASES_SCALE; FTFORCE_CASES
  // sets the count directly).  The mix has ties (duplicated / negated columns, integer
  // data on {0,1} boxes), fixed variables, zero and rank-deficient C, redundant
  // (rank-deficient) equality rows, and problems up to the size limits.  The residual
  // C x - d and the objective are unique, x only where C has full column rank, so those
  // are compared, and both answers must carry a KKT certificate.
  const int cases = ftforce::test::cases(100000);
  Rng rng(env_seed() + 10);
  auto ws = std::make_unique<Workspace>();
  Result fast, ref;
  int same_iterations = 0, same_x = 0, with_eq = 0;
  for (int k = 0; k < cases; ++k) {
    const int n = k % 4 == 0 ? random_n_small(rng) : rng.integer(1, kMaxVariables);
    const int me = rng.coin(0.4) ? 0 : rng.integer(1, std::min(kMaxEqualities, n));
    const Case c = k % 5 == 0 ? degenerate_case(rng, n, std::min(me, 3)) : random_case(rng, n, me);
    const bool box = me == 0 && rng.coin(0.5);
    const Status sf = box ? solve_box(c.pb, nullptr, *ws, fast) : solve(c.pb, c.x0, nullptr, *ws, fast);
    const Status sr = box ? detail::solve_box_impl<CheckedTag, true>(c.pb, nullptr, *ws, ref, -1)
                          : detail::solve_impl<CheckedTag, true>(c.pb, c.x0, nullptr, *ws, ref, -1);
    SCOPED_TRACE("case " + std::to_string(k) + " n " + std::to_string(n) + " me " + std::to_string(me) + " " +
                 ftforce::test::describe_seed(100000));
    ASSERT_EQ(sf, Status::Optimal);
    ASSERT_EQ(sr, Status::Optimal);
    const Vector xmax = fast.x.cwiseAbs().cwiseMax(ref.x.cwiseAbs());
    const Scales s = scales_of(c.pb, xmax);
    ASSERT_NEAR(fast.objective, ref.objective, kTestTol * s.obj_scale);
    const double res_scale = s.d_norm + s.c_norm * s.x_scale;
    ASSERT_LE((fast.residual - ref.residual).lpNorm<Eigen::Infinity>(), kTestTol * res_scale);
    const std::string kkt = kkt_failure(c.pb, fast);
    ASSERT_TRUE(kkt.empty()) << kkt;
    same_iterations += fast.iterations == ref.iterations;
    same_x += (fast.x - ref.x).lpNorm<Eigen::Infinity>() <= kTestTol * s.x_scale;
    with_eq += me > 0;
  }
  std::printf("[bvls] kernels vs reference: %d cases (%d with equalities), same iterations %d, same x %d\n", cases,
              with_eq, same_iterations, same_x);
  // Same method and decisions: the paths may part only where rounding decides a tie
  // (measured: 1.2 % of this mix, nearly all on the integer {0,1} problems).
  EXPECT_GE(same_iterations, cases - cases / 20);
}

// The lexicographic problem's own shapes, which the kernels' shortcuts target (issue 14):
// stage 1 min ||[A I] x - d|| over a box (m rows, h + m variables: a wide least-squares
// subproblem whenever more than m variables are free, solved through a QR of its transpose
// when it has full row rank), then stage 2 min ||x_human|| subject to [A I] x = [A I] x1
// (m equality rows, full row rank, whose first factorisation is reused).  A is random,
// rank deficient, has zero columns, duplicated or negated columns (ties), integer data;
// some bounds are equal, some infinite.  Both stages are compared with the reference
// factorisations (residual and objective, unique; x and the iterations where they agree),
// both answers carry a KKT certificate.  10^5 problems times FTFORCE_CASES_SCALE.
TEST(BvlsReference, LexicographicStagesAgreeWithReferenceFactorisations) {
  const int cases = ftforce::test::cases(100000);
  Rng rng(env_seed() + 14);
  auto ws = std::make_unique<Workspace>();
  Result fast, ref;
  long solves = 0, same_iterations = 0;
  for (int k = 0; k < cases; ++k) {
    const int m = rng.integer(1, std::min(kMaxEqualities, kMaxVariables / 2));
    const int h = rng.integer(1, kMaxVariables - m);
    const int n = h + m;
    const bool integer = k % 5 == 0;
    auto draw = [&]() { return integer ? static_cast<double>(rng.integer(-1, 1)) : rng.normal(); };
    MatrixXd a(m, h);
    const double kind = rng.uniform(0.0, 1.0);
    if (kind < 0.3) {  // low rank
      const int r = rng.integer(0, std::min(m, h));
      MatrixXd u(m, r), v(r, h);
      for (int i = 0; i < m; ++i)
        for (int q = 0; q < r; ++q) u(i, q) = draw();
      for (int q = 0; q < r; ++q)
        for (int j = 0; j < h; ++j) v(q, j) = draw();
      a = u * v;
    } else {
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < h; ++j) a(i, j) = draw();
    }
    for (int j = 0; j < h; ++j) {
      const double t = rng.uniform(0.0, 1.0);
      if (t < 0.1) a.col(j).setZero();
      else if (t < 0.25 && j > 0) a.col(j) = (rng.coin(0.5) ? 1.0 : -1.0) * a.col(rng.integer(0, j - 1));
    }
    Case c;
    Problem& pb = c.pb;
    pb.C.setZero(m, n);
    pb.C.leftCols(h) = a;
    pb.C.rightCols(m).setIdentity();
    pb.d.resize(m);
    for (int i = 0; i < m; ++i) pb.d[i] = integer ? static_cast<double>(rng.integer(-3, 3)) : 3.0 * rng.normal();
    pb.E.resize(0, n);
    pb.f.resize(0);
    pb.lo.resize(n);
    pb.hi.resize(n);
    for (int j = 0; j < n; ++j) {
      const double t = rng.uniform(0.0, 1.0);
      const double w = integer ? 1.0 : rng.uniform(0.1, 2.0);
      pb.lo[j] = -w;
      pb.hi[j] = w;
      if (t < 0.1) {
        pb.lo[j] = -kInf;  // half-infinite
      } else if (t < 0.15) {
        pb.lo[j] = pb.hi[j] = integer ? 0.0 : rng.uniform(-w, w);  // equal bounds
      } else if (t < 0.2) {
        pb.hi[j] = kInf;
      }
    }
    SCOPED_TRACE("case " + std::to_string(k) + " m " + std::to_string(m) + " h " + std::to_string(h) + " " +
                 ftforce::test::describe_seed(100000));
    // Stage 1 from 0 clipped into the box (solve_box), both paths.
    ASSERT_EQ(solve_box(pb, nullptr, *ws, fast), Status::Optimal);
    ASSERT_EQ((detail::solve_box_impl<CheckedTag, true>(pb, nullptr, *ws, ref, -1)), Status::Optimal);
    for (int stage = 0; stage < 2; ++stage) {
      const Vector xmax = fast.x.cwiseAbs().cwiseMax(ref.x.cwiseAbs());
      const Scales s = scales_of(pb, xmax);
      ASSERT_NEAR(fast.objective, ref.objective, kTestTol * s.obj_scale) << "stage " << stage + 1;
      ASSERT_LE((fast.residual - ref.residual).lpNorm<Eigen::Infinity>(), kTestTol * (s.d_norm + s.c_norm * s.x_scale))
          << "stage " << stage + 1;
      const std::string kkt = kkt_failure(pb, fast);
      ASSERT_TRUE(kkt.empty()) << "stage " << stage + 1 << ": " << kkt;
      ++solves;
      same_iterations += fast.iterations == ref.iterations;
      if (stage == 1) break;
      // Stage 2 from the library's stage-1 answer: the stage-1 fit becomes the equality,
      // the objective the human block.
      c.x0 = fast.x;
      std::array<Bound, kMaxVariables> warm = fast.active;
      pb.E = pb.C;
      pb.f = pb.C * c.x0;
      pb.C.setZero(m, n);
      for (int i = 0; i < m; ++i) pb.C(i, h + i) = 1.0;
      pb.d.setZero(m);
      ASSERT_EQ(solve(pb, c.x0, warm.data(), *ws, fast), Status::Optimal);
      ASSERT_EQ((detail::solve_impl<CheckedTag, true>(pb, c.x0, warm.data(), *ws, ref, -1)), Status::Optimal);
    }
  }
  std::printf("[bvls] lexicographic stages vs reference: %ld solves, same iterations %ld\n", solves, same_iterations);
  EXPECT_GE(same_iterations, solves - solves / 20);
}

}  // namespace
