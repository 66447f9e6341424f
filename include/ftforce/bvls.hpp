// ftforce/bvls.hpp -- bounded, equality-constrained linear least squares.
//
// This module solves every stage of ftforce's lexicographic force-jump
// minimisation.  Each stage is
//
//     minimise   1/2 || C x - d ||^2
//     subject to E x = f                (me >= 0 rows, may be empty)
//                lo <= x <= hi          (lo == hi fixes a variable, +-inf allowed)
//
// with at most kMaxVariables variables, kMaxRows objective rows and
// kMaxEqualities equality rows.  C^T C may be singular; the solver then returns
// one minimiser (the residual C x - d and the objective are unique, x is not).
//
// Method: primal active-set method on the bound constraints (the family of
// Stark & Parker's BVLS and Nocedal & Wright, Alg. 16.3), started from a
// feasible point supplied by the caller, optionally warm-started with a
// working set.  The equality rows are always active and handled through an
// orthonormal nullspace basis of E restricted to the free variables; each
// subproblem is a rank-revealing minimum-norm least-squares solve.  Every
// iteration factors afresh (Householder QR of E_F^T and of C_F Z), on hand-written
// kernels over fixed-size arrays (detail::colpiv_qr & co.); Q is applied as
// reflectors, never formed, except Z when that takes fewer sweeps.  Where a matrix has
// full rank with a margin of 1e4 over the rank tolerance, its solution does not depend
// on a pivot order, so an unpivoted QR serves (of the transpose when C_F Z is wide);
// otherwise the column-pivoted QR decides the rank.  The first iteration of a problem
// with equalities reuses the factorisation of the working-set check.
// The previous Eigen-decomposition path stays as the tests' reference
// (detail::solve_impl<Tag, true>); see BENCHMARKS.md for what was measured.
//
// Real-time contract: solve() and solve_box() are noexcept, never throw and
// never touch the heap.  All storage lives in fixed-maximum-size Eigen objects
// inside Problem / Workspace / Result, which the caller owns and reuses.
// Resizing those objects within their maximum sizes does not allocate.
//
// Dependencies: Eigen (Core, QR) and the C++ standard library only.  This
// header touches no global state.  The algorithm is implemented in templates in
// namespace detail below (instantiated by src/bvls.cpp for solve / solve_box, and
// by the tests with a private tag so that Eigen's runtime malloc guard covers
// the solver code compiled in the test translation unit).
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ftforce::bvls {

// ---------------------------------------------------------------- limits ----
inline constexpr int kMaxVariables = 16;   ///< n, number of unknowns
inline constexpr int kMaxRows = 16;        ///< m, rows of C (and entries of d)
inline constexpr int kMaxEqualities = 8;   ///< me, rows of E (and entries of f)

// ------------------------------------------------------------ tolerances ----
// All tolerances are relative, so that scaling C, d (and hence x) by constants
// does not change the decisions.  Scales used below (recomputed at the current
// iterate x where it matters):
//   c_norm  = ||C||_F,  d_norm = ||d||_2,
//   x_scale = max(||x||_inf, d_norm / c_norm)                (0/0 treated as 0)
//   g_scale = c_norm * (c_norm * ||x||_2 + d_norm)   bounds ||C^T (C x - d)||_2
// The equality rows are internally normalised to unit 2-norm (this changes
// neither the feasible set nor E^T lambda), so their tolerances are absolute.

/// Start point feasibility: bounds may be violated by kFeasibilityTol*x_scale,
/// row i of E x = f by kFeasibilityTol*(||E_i||_1 ||x0||_inf + |f_i|).  Beyond
/// that solve() returns Status::InfeasibleStart.  Within it, x0 is clipped
/// into the box (which perturbs E x = f by at most the same order).
inline constexpr double kFeasibilityTol = 1e-9;
/// Rank decisions: a pivot of the column-pivoted QR of (C_F Z) counts as
/// nonzero iff |R_kk| > kRankTol * c_norm; of the QR of E_F^T (unit rows) iff
/// |R_kk| > kRankTol.  Directions with smaller gain are treated as exactly
/// singular, which changes the objective by O(kRankTol^2) relatively.
inline constexpr double kRankTol = 1e-11;
/// A step p is treated as zero iff ||p||_inf <= kStepTol * x_scale.
inline constexpr double kStepTol = 1e-12;
/// The ratio test ignores step components |p_i| <= kDirectionTol*||p||_inf,
/// so rounding noise cannot block a step; the free variables are clipped into
/// the box afterwards (moving them by at most that relative amount).
inline constexpr double kDirectionTol = 1e-12;
/// A bound multiplier has the wrong sign iff it exceeds kMultiplierTol*g_scale
/// in the wrong direction.
inline constexpr double kMultiplierTol = 1e-11;
/// After this many consecutive iterations that change the working set without
/// moving x, ties are broken by smallest index (Bland) until x moves again.
inline constexpr int kBlandAfter = 3;
inline constexpr double kGapTol = 1e-8;
inline constexpr double kGapNoise = 4.0;

/// Default iteration cap used when max_iterations < 0.
inline constexpr int default_max_iterations(int n, int me) noexcept { return 10 * (n + me) + 20; }

// ----------------------------------------------------------------- types ----
/// m x n objective matrix, m <= kMaxRows, n <= kMaxVariables.
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxVariables>;
/// me x n equality matrix, me <= kMaxEqualities.
using EqMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxEqualities, kMaxVariables>;
/// n-vector over the variables.
using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVariables, 1>;
/// m-vector over the objective rows.
using RowVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;
/// me-vector over the equality rows.
using EqVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxEqualities, 1>;
/// n x n (square over the variables), used internally.
using SquareMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVariables, kMaxVariables>;
/// n x me (E transposed), used internally.
using EqTransposeMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVariables, kMaxEqualities>;

/// Role of one variable in the working set.
enum class Bound : std::int8_t {
  Free = 0,   ///< not held at a bound (may still sit on one)
  Lower = 1,  ///< held at lo
  Upper = 2,  ///< held at hi
  Fixed = 3,  ///< lo == hi; always held, multiplier unrestricted in sign
};

enum class Status : int {
  Optimal = 0,          ///< KKT conditions hold to the tolerances above
  IterationLimit = 1,   ///< cap reached; x is feasible, objective <= start objective
  InvalidInput = -1,    ///< inconsistent sizes, NaN/inf data, lo > hi, bad bound values
  InfeasibleStart = -2, ///< x0 violates bounds or E x0 = f beyond kFeasibilityTol
};

/// Static, human-readable name of a status.
inline constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Optimal: return "Optimal";
    case Status::IterationLimit: return "IterationLimit";
    case Status::InvalidInput: return "InvalidInput";
    case Status::InfeasibleStart: return "InfeasibleStart";
  }
  return "Unknown";
}

/// Static, human-readable name of a bound role.
inline constexpr const char* to_string(Bound b) noexcept {
  switch (b) {
    case Bound::Free: return "Free";
    case Bound::Lower: return "Lower";
    case Bound::Upper: return "Upper";
    case Bound::Fixed: return "Fixed";
  }
  return "Unknown";
}

/// One problem instance.  Plain data; fill with resize() + assignments (no
/// allocation).  n is C.cols().
struct Problem {
  Matrix C;     ///< m x n objective matrix (m may be 0)
  RowVector d;  ///< m     objective target
  EqMatrix E;   ///< me x n equality matrix; me == 0 means no equalities (then E.cols() is ignored)
  EqVector f;   ///< me    equality right-hand side
  Vector lo;    ///< n     lower bounds, may be -inf, never +inf or NaN
  Vector hi;    ///< n     upper bounds, may be +inf, never -inf or NaN; lo <= hi
};

/// Output of one solve.  For InvalidInput only status/iterations are
/// meaningful (x is a copy of x0 when sizes allow); for InfeasibleStart also
/// bound_violation / equality_residual (of x0).
struct Result {
  Status status = Status::InvalidInput;
  int iterations = 0;            ///< working-set iterations performed (each adds, drops, or certifies)
  int degenerate_iterations = 0; ///< of those, zero-length steps (a bound added without moving x)
  int bland_iterations = 0;      ///< of those, run under the smallest-index anti-cycling rule
  Vector x;                      ///< n    final iterate (feasible for Optimal / IterationLimit)
  std::array<Bound, kMaxVariables> active{};  ///< [0, n) final working set, usable as the next warm start
  double objective = 0.0;        ///< 1/2 ||C x - d||^2
  RowVector residual;            ///< m    C x - d
  Vector multipliers;            ///< n    bound multipliers mu (0 for Free); g = E^T lambda + mu
  EqVector lambda;               ///< me   equality multipliers (for the caller's E, f)
  double stationarity = 0.0;     ///< max |g_j - (E^T lambda)_j| over free variables, g = C^T (C x - d)
  double sign_violation = 0.0;   ///< max wrong-sign multiplier over Lower/Upper (0 when KKT sign holds;
                                 ///< may exceed the tolerance only for a bound that rounding made
                                 ///< re-block right after its release -- check it when in doubt)
  double bound_violation = 0.0;  ///< max(lo - x, x - hi, 0) over all variables
  double equality_residual = 0.0;///< ||E x - f||_inf (0 when me == 0)
};

/// Scratch storage for solve().  Construct once (e.g. as a member of the
/// caller), reuse for every solve; never shrinks or grows on the heap.  The
/// members are implementation details; their documented dimensions refer to
/// the current iteration (nf free variables, nz = nf - rank(E_F)).
struct Workspace {
  EqMatrix es;            ///< me x n  E with rows normalised to unit 2-norm
  EqVector fs;            ///< me      f scaled like es
  EqVector row_scale;     ///< me      1/||E_i|| (1 for zero rows)
  Vector x;               ///< n       current iterate
  Vector x_start;         ///< n       start point built by solve_box
  Vector p;               ///< n       step (zero on bound variables)
  Vector g;               ///< n       gradient C^T (C x - d)
  Vector etl;             ///< n       E^T lambda
  Vector mu;              ///< n       g - E^T lambda
  RowVector r;            ///< m       residual C x - d
  RowVector rhs;          ///< m       right-hand side of the reduced LS
  Matrix cf;              ///< m x nf  C restricted to free columns
  EqTransposeMatrix eft;  ///< nf x me E_F^T (scaled rows)
  SquareMatrix q;         ///< nf x nf orthogonal factor of eft; trailing nz columns span null(E_F)
  Matrix a;               ///< m x nz  C_F Z, the reduced least-squares matrix
  SquareMatrix mt;        ///< nz x r  [R11 R12]^T of the QR of a, for the minimum-norm solve
  Vector y;               ///< nz      reduced step
  Vector w;               ///< max(nz, me) permuted solution / scratch
  Vector z;               ///< r       triangular-solve scratch
  Vector vf;              ///< nf      step / gradient on the free variables
  EqVector lam;           ///< me      multipliers of the scaled rows
  Eigen::ColPivHouseholderQR<EqTransposeMatrix> eq_qr;  ///< QR of eft (E_F^T P = Q R)
  Eigen::ColPivHouseholderQR<Matrix> ls_qr;             ///< QR of a   (a P = Q R)
  Eigen::HouseholderQR<SquareMatrix> mn_qr;             ///< QR of mt  (minimum-norm completion)
  /// Fixed-size scratch of the library's kernels (detail::colpiv_qr & co.): column-major
  /// arrays with leading dimension kMaxVariables (>= kMaxRows).  The Eigen members above
  /// eft .. mn_qr serve only the reference instantiation (detail::solve_impl<Tag, true>),
  /// except q, whose storage the kernels use for Z (nf x nz, leading dimension
  /// kMaxVariables) when they form it.
  struct Kernel {
    double eq[kMaxVariables * kMaxEqualities]{};   ///< QR of E_F^T (nf x me), reflectors below R
    double eq_tau[kMaxEqualities]{};
    int eq_perm[kMaxEqualities]{};                 ///< column k of E_F^T P is row eq_perm[k] of E
    double ls[kMaxVariables * kMaxVariables]{};    ///< QR of C_F Z (m x nz)
    double ls_tau[kMaxVariables]{};
    int ls_perm[kMaxVariables]{};
    double mn[kMaxVariables * kMaxVariables]{};    ///< QR of [R11 R12]^T (nz x r)
    double mn_tau[kMaxVariables]{};
    double norm_upd[kMaxVariables]{};              ///< column norms, downdated
    double norm_dir[kMaxVariables]{};              ///< column norms, last computed directly
    double v[kMaxVariables]{};                     ///< vector scratch (length nf or m)
    double rhs[kMaxVariables]{};                   ///< Q^T (-r), length m
  } kernel;
  std::array<int, kMaxVariables> free_idx{};            ///< [0, nf) indices of the free variables
  std::array<Bound, kMaxVariables> state{};             ///< [0, n) working set
  std::array<bool, kMaxVariables> no_release{};         ///< [0, n) bounds not to release until x moves
};

/// Solves the problem from the feasible start x0 (n-vector, E x0 = f and
/// lo <= x0 <= hi up to kFeasibilityTol).
///
/// warm_active: nullptr, or n entries giving the initial working set.  An
///   entry Lower/Upper is honoured only when that bound is finite and x0 lies
///   on it (within the feasibility tolerance; x0 is then snapped onto it);
///   otherwise, and for Free or unknown values, the variable starts free.
///   Without a warm start every variable that x0 places on a bound starts
///   held there.  Fixed variables (lo == hi) are always held.
///   Bounds that would make the working set linearly dependent with the
///   equality rows are released before the first iteration.
/// max_iterations: < 0 selects default_max_iterations(n, me).
/// Returns result.status.  noexcept, no heap allocation.
Status solve(const Problem& problem, const Vector& x0, const Bound* warm_active, Workspace& workspace,
             Result& result, int max_iterations = -1) noexcept;

/// Pure bound-constrained case (problem.E must have 0 rows, else InvalidInput):
/// starts from 0 clipped into the box, with warm-start variables placed on the
/// bound they name (if finite).  warm_active as in solve().
Status solve_box(const Problem& problem, const Bound* warm_active, Workspace& workspace, Result& result,
                 int max_iterations = -1) noexcept;

// ======================================================== implementation ====
namespace detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Marks result as InvalidInput: numeric fields NaN, per-row vectors empty.
inline Status mark_invalid(Result& res) noexcept {
  res.status = Status::InvalidInput;
  res.iterations = 0;
  res.degenerate_iterations = 0;
  res.bland_iterations = 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  res.objective = res.stationarity = res.sign_violation = nan;
  res.bound_violation = res.equality_residual = nan;
  res.active.fill(Bound::Free);
  res.residual.resize(0);
  res.multipliers.resize(0);
  res.lambda.resize(0);
  return res.status;
}

// ------------------------------------------------------ small kernels ----
// Unblocked Householder QR on fixed-size column-major arrays (leading dimension kLd),
// the same arithmetic as Eigen's ColPivHouseholderQR / HouseholderQR (LAPACK xGEQPF
// pivoting with the LAWN 176 norm downdate), without the generic-size overhead.
inline constexpr int kLd = kMaxVariables;
static_assert(kMaxRows <= kLd && kMaxEqualities <= kLd, "kernel arrays use kMaxVariables rows");

/// Reflector H = I - tau v v^T, v = [1; x[1..len)], with H x = [beta; 0]; x[1..len)
/// becomes v's essential part.  Returns beta (Eigen's makeHouseholderInPlace).
inline double make_householder(double* x, int len, double& tau) noexcept {
  double tail = 0.0;
  for (int i = 1; i < len; ++i) tail += x[i] * x[i];
  const double c0 = x[0];
  if (tail <= std::numeric_limits<double>::min()) {
    tau = 0.0;
    for (int i = 1; i < len; ++i) x[i] = 0.0;
    return c0;
  }
  double beta = std::sqrt(c0 * c0 + tail);
  if (c0 >= 0.0) beta = -beta;
  const double den = c0 - beta;
  for (int i = 1; i < len; ++i) x[i] /= den;
  tau = (beta - c0) / beta;
  return beta;
}

/// y[0..len) <- H y for the reflector with essential part ess[0..len-1).
inline void apply_householder(const double* __restrict ess, int len, double tau, double* __restrict y) noexcept {
  if (tau == 0.0) return;
  double s = y[0];
  for (int i = 1; i < len; ++i) s += ess[i - 1] * y[i];
  s *= tau;
  y[0] -= s;
  for (int i = 1; i < len; ++i) y[i] -= s * ess[i - 1];
}

inline double column_norm(const double* c, int len) noexcept {
  double s = 0.0;
  for (int i = 0; i < len; ++i) s += c[i] * c[i];
  return std::sqrt(s);
}

/// In-place column-pivoted QR a P = Q R of the rows x cols matrix a: R on and above the
/// diagonal, reflector k below it (tau[k]); position k of a P holds column perm[k] of a.
/// norms_ready: nu[0..cols) already holds the column norms of a.
inline void colpiv_qr(double* a, int rows, int cols, double* tau, int* perm, double* nu, double* nd,
                      bool norms_ready = false) noexcept {
  const int size = std::min(rows, cols);
  for (int j = 0; j < cols; ++j) {
    if (!norms_ready) nu[j] = column_norm(a + j * kLd, rows);
    nd[j] = nu[j];
    perm[j] = j;
  }
  constexpr double downdate_threshold = 1.4901161193847656e-08;  // sqrt(eps), as Eigen
  for (int k = 0; k < size; ++k) {
    int big = k;
    for (int j = k + 1; j < cols; ++j)
      if (nu[j] > nu[big]) big = j;
    if (big != k) {
      double* ck = a + k * kLd;
      double* cb = a + big * kLd;
      for (int i = 0; i < rows; ++i) std::swap(ck[i], cb[i]);
      std::swap(nu[k], nu[big]);
      std::swap(nd[k], nd[big]);
      std::swap(perm[k], perm[big]);
    }
    double* x = a + k * kLd + k;
    const int len = rows - k;
    x[0] = make_householder(x, len, tau[k]);
    for (int j = k + 1; j < cols; ++j) {
      double* cj = a + j * kLd;
      apply_householder(x + 1, len, tau[k], cj + k);
      if (nu[j] != 0.0) {
        double t = std::abs(cj[k]) / nu[j];
        t = (1.0 + t) * (1.0 - t);
        t = t < 0.0 ? 0.0 : t;
        const double ratio = nu[j] / nd[j];
        if (t * ratio * ratio <= downdate_threshold) {
          nd[j] = nu[j] = column_norm(cj + k + 1, rows - k - 1);
        } else {
          nu[j] *= std::sqrt(t);
        }
      }
    }
  }
}

/// In-place unpivoted Householder QR (Eigen's HouseholderQR, unblocked).
inline void householder_qr(double* a, int rows, int cols, double* tau) noexcept {
  const int size = std::min(rows, cols);
  for (int k = 0; k < size; ++k) {
    double* x = a + k * kLd + k;
    const int len = rows - k;
    x[0] = make_householder(x, len, tau[k]);
    for (int j = k + 1; j < cols; ++j) apply_householder(x + 1, len, tau[k], a + j * kLd + k);
  }
}

/// True iff every p[0..n) is finite: inf * 0 and NaN * 0 are NaN, so the sum stays 0 only then.
inline bool all_finite(const double* p, Eigen::Index n) noexcept {
  double s = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) s += p[i] * 0.0;
  return s == 0.0;
}

/// Number of leading diagonal entries of a factored kernel matrix above tol.
inline int kernel_rank(const double* a, int size, double tol) noexcept {
  int r = 0;
  while (r < size && std::abs(a[r * kLd + r]) > tol) ++r;
  return r;
}

/// z[0..r) <- R^{-1} z for the upper-triangular leading r x r block of a.
inline void upper_solve(const double* a, int r, double* z) noexcept {
  for (int i = r - 1; i >= 0; --i) {
    double s = z[i];
    for (int l = i + 1; l < r; ++l) s -= a[l * kLd + i] * z[l];
    z[i] = s / a[i * kLd + i];
  }
}

/// z[0..r) <- R^{-T} z for the upper-triangular leading r x r block of a.
inline void upper_transpose_solve(const double* a, int r, double* z) noexcept {
  for (int i = 0; i < r; ++i) {
    double s = z[i];
    const double* ci = a + i * kLd;
    for (int l = 0; l < i; ++l) s -= ci[l] * z[l];
    z[i] = s / ci[i];
  }
}

/// The active-set solver.  Tag only distinguishes instantiations (the library
/// uses one, tests compiled with EIGEN_RUNTIME_NO_MALLOC use their own), so
/// nothing here is compiled unless instantiated.  Reference = true selects the
/// previous factorisations (Eigen's ColPivHouseholderQR / HouseholderQR and a
/// materialised Q) instead of the fixed-size kernels above: same method, same
/// decisions, kept only as the tests' reference; the library never instantiates it.
template <class Tag, bool Reference = false>
class ActiveSetSolver {
 public:
  ActiveSetSolver(const Problem& pb, Workspace& ws) noexcept : pb_(pb), ws_(ws) {}

  Status run(const Vector& x0, const Bound* warm, Result& res, int max_iterations) noexcept {
    res.iterations = 0;
    res.degenerate_iterations = 0;
    res.bland_iterations = 0;
    res.x = x0;
    if (!validate(x0)) return mark_invalid(res);

    n_ = pb_.C.cols();
    m_ = pb_.C.rows();
    me_ = pb_.E.rows();
    d_norm_ = pb_.d.norm();
    if constexpr (!Reference) {
      // One pass over C gives its column norms, ||C||_F (the same sum, in column order:
      // equal to Eigen's norm() up to rounding) and the finiteness of C and d: a finite
      // sum of squares has finite terms (NaN and inf propagate), and only a sum that
      // overflowed or is not finite needs the entry-by-entry test.  The zero columns (the
      // later stages' C selects one block) are marked so that the residual and the
      // gradient skip them; the norm is 0 also for tiny entries whose squares underflow,
      // so those columns are checked entry by entry.
      const double* c = pb_.C.data();
      double total = 0.0;
      if (m_ == 6) {  // compile-time m, as in compute_residual
        total = column_norms<6>(c);
      } else if (m_ == 3) {
        total = column_norms<3>(c);
      } else {
        total = column_norms<0>(c);
      }
      c_norm_ = std::sqrt(total);
      if (!std::isfinite(total) && !all_finite(c, pb_.C.size())) return mark_invalid(res);
      if (!std::isfinite(d_norm_) && !all_finite(pb_.d.data(), pb_.d.size())) return mark_invalid(res);
    } else {
      c_norm_ = pb_.C.norm();
    }
    equilibrate_rows();
    if (!start_is_feasible(x0)) {
      mark_invalid(res);
      res.status = Status::InfeasibleStart;
      res.bound_violation = bound_violation_of(x0);
      res.equality_residual = equality_residual_of(x0);
      return res.status;
    }

    init_working_set(x0, warm);
    if (me_ > 0) make_working_set_independent();

    const int cap = max_iterations < 0 ? default_max_iterations(static_cast<int>(n_), static_cast<int>(me_))
                                       : max_iterations;
    int degenerate_run = 0;   // consecutive iterations without movement
    int last_released = -1;   // variable released by the previous iteration
    bool residual_stale = true;  // x changed since compute_residual (a release leaves x alone)
    for (int it = 0; it < cap; ++it) {
      res.iterations = it + 1;
      const bool bland = degenerate_run >= kBlandAfter;
      res.bland_iterations += bland ? 1 : 0;

      if (Reference || residual_stale) compute_residual();
      residual_stale = false;
      bool moved = false;
      if (compute_direction()) {
        int block = -1;
        const double alpha = ratio_test(bland, block);
        moved = alpha > 0.0;
        take_step(alpha, block);
        if (moved) {
          degenerate_run = 0;
          ws_.no_release.fill(false);
        } else {
          ++degenerate_run;
          ++res.degenerate_iterations;
          // Theory says a just-released bound is left, not re-hit; if rounding
          // says otherwise, keep it held until x moves so it cannot ping-pong.
          if (block >= 0 && block == last_released) ws_.no_release[static_cast<std::size_t>(block)] = true;
        }
        last_released = -1;
        if (block >= 0) {  // working set grew; new subproblem
          residual_stale = true;
          continue;
        }
        compute_residual();        // full step: at the subspace minimiser
      }

      compute_multipliers();
      int release = choose_release(bland);
      if (release < 0) release = gap_release(bland);
      if (release < 0) return finish(Status::Optimal, res);
      ws_.state[static_cast<std::size_t>(release)] = Bound::Free;
      factored_ = false;
      last_released = release;
      if (!moved) ++degenerate_run;
    }
    if (Reference || residual_stale) compute_residual();
    if (!factored_) {
      gather_free();
      factor_equalities();
    }
    compute_multipliers();
    return finish(Status::IterationLimit, res);
  }

 private:
  using Index = Eigen::Index;

  // ---------------------------------------------------------- input checks --
  bool validate(const Vector& x0) const noexcept {
    const Index n = pb_.C.cols();
    if (pb_.d.size() != pb_.C.rows() || pb_.lo.size() != n || pb_.hi.size() != n || x0.size() != n) return false;
    if (pb_.f.size() != pb_.E.rows()) return false;
    if (pb_.E.rows() > 0 && pb_.E.cols() != n) return false;
    if constexpr (Reference) {
      if (!pb_.C.allFinite() || !pb_.d.allFinite() || !x0.allFinite() || !pb_.f.allFinite()) return false;
      if (pb_.E.rows() > 0 && !pb_.E.allFinite()) return false;
    } else {
      // One branch-free pass per array (Eigen's allFinite tests every entry in turn).  C and
      // d are checked by run() through the norms it needs anyway.
      if (!all_finite(x0.data(), x0.size()) || !all_finite(pb_.f.data(), pb_.f.size())) return false;
      if (pb_.E.rows() > 0 && !all_finite(pb_.E.data(), pb_.E.size())) return false;
    }
    for (Index j = 0; j < n; ++j) {
      const double l = pb_.lo[j], h = pb_.hi[j];
      if (std::isnan(l) || std::isnan(h) || l > h || l == kInf || h == -kInf) return false;
    }
    return true;
  }

  // Normalise equality rows so rank and feasibility tests are scale free.
  void equilibrate_rows() noexcept {
    ws_.es.resize(me_, n_);
    ws_.fs.resize(me_);
    ws_.row_scale.resize(me_);
    for (Index i = 0; i < me_; ++i) {
      const double s = pb_.E.row(i).norm();
      const double inv = s > 0.0 ? 1.0 / s : 1.0;
      ws_.es.row(i) = pb_.E.row(i) * inv;
      ws_.fs[i] = pb_.f[i] * inv;
      ws_.row_scale[i] = inv;
    }
  }

  // max |x_j| (0 for an empty x); a plain loop: the maximum is exact in any order.
  static double inf_norm(const Vector& x) noexcept {
    double v = 0.0;
    for (Index j = 0; j < x.size(); ++j) v = std::max(v, std::abs(x[j]));
    return v;
  }

  double x_scale_of(const Vector& x) const noexcept {
    const double xs = inf_norm(x);
    return c_norm_ > 0.0 ? std::max(xs, d_norm_ / c_norm_) : xs;
  }

  bool start_is_feasible(const Vector& x0) const noexcept {
    const double tol_b = kFeasibilityTol * x_scale_of(x0);
    for (Index j = 0; j < n_; ++j)
      if (x0[j] < pb_.lo[j] - tol_b || x0[j] > pb_.hi[j] + tol_b) return false;
    const double x_inf = inf_norm(x0);
    for (Index i = 0; i < me_; ++i) {
      double dot = 0.0, l1 = 0.0;  // es.row(i) . x0 and ||es.row(i)||_1, in column order
      for (Index j = 0; j < n_; ++j) {
        const double e = ws_.es(i, j);
        dot += e * x0[j];
        l1 += std::abs(e);
      }
      const double res_i = std::abs(dot - ws_.fs[i]);
      const double tol_i = kFeasibilityTol * (l1 * x_inf + std::abs(ws_.fs[i]));
      if (res_i > tol_i) return false;
    }
    return true;
  }

  double bound_violation_of(const Vector& x) const noexcept {
    double v = 0.0;
    for (Index j = 0; j < n_; ++j) {
      const double below = pb_.lo[j] - x[j], above = x[j] - pb_.hi[j];
      if (below > v) v = below;
      if (above > v) v = above;
    }
    return v;
  }

  double equality_residual_of(const Vector& x) const noexcept {
    double v = 0.0;
    for (Index i = 0; i < me_; ++i) {
      double dot = 0.0;  // E.row(i) . x in column order
      for (Index j = 0; j < n_; ++j) dot += pb_.E(i, j) * x[j];
      v = std::max(v, std::abs(dot - pb_.f[i]));
    }
    return v;
  }

  // --------------------------------------------------------- working set --
  void init_working_set(const Vector& x0, const Bound* warm) noexcept {
    ws_.x = x0;
    const double tol_b = kFeasibilityTol * x_scale_of(x0);
    ws_.state.fill(Bound::Free);
    ws_.no_release.fill(false);
    for (Index j = 0; j < n_; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const double l = pb_.lo[j], h = pb_.hi[j];
      double& xj = ws_.x[j];
      xj = std::min(std::max(xj, l), h);
      if (l == h) {
        ws_.state[ju] = Bound::Fixed;
        xj = l;
        continue;
      }
      const bool at_lo = std::isfinite(l) && xj - l <= tol_b;
      const bool at_hi = std::isfinite(h) && h - xj <= tol_b;
      Bound want = Bound::Free;
      if (warm != nullptr) {
        want = warm[j];
      } else if (at_lo) {
        want = Bound::Lower;
      } else if (at_hi) {
        want = Bound::Upper;
      }
      if (want == Bound::Lower && at_lo) {
        ws_.state[ju] = Bound::Lower;
        xj = l;
      } else if (want == Bound::Upper && at_hi) {
        ws_.state[ju] = Bound::Upper;
        xj = h;
      }
    }
    factored_ = false;
  }

  // Rank of E restricted to the columns whose state satisfies pred.
  template <class Pred>
  Index eq_rank_of(Pred pred) noexcept {
    Index nf = 0;
    for (Index j = 0; j < n_; ++j)
      if (pred(j)) ws_.free_idx[static_cast<std::size_t>(nf++)] = static_cast<int>(j);
    if (nf == 0) return 0;
    if constexpr (!Reference) {
      return kernel_factor_eft(nf);
    } else {
      ws_.eft.resize(nf, me_);
      for (Index k = 0; k < nf; ++k) ws_.eft.row(k) = ws_.es.col(ws_.free_idx[static_cast<std::size_t>(k)]).transpose();
      ws_.eq_qr.compute(ws_.eft);
      return leading_rank(ws_.eq_qr.matrixQR(), kRankTol);
    }
  }

  // The working set {E rows} U {held bounds} must be linearly independent, i.e.
  // rank(E_F) == rank(E over non-fixed columns); otherwise lambda is not unique
  // and bound multipliers are meaningless.  Release held bounds (in index
  // order) that raise rank(E_F) until it matches.  Blocking steps preserve the
  // property (a blocking column is a combination of the other free columns).
  void make_working_set_independent() noexcept {
    Index current = eq_rank_of([&](Index j) { return ws_.state[static_cast<std::size_t>(j)] == Bound::Free; });
    if constexpr (!Reference) {
      // rank(E_F) = me already: no release can raise it, and the factorisation just made is
      // the first iteration's (same free set), so compute_direction reuses it.
      if (current == me_) {
        gather_free();
        eq_rank_ = current;
        factored_ = true;
        return;
      }
    }
    const Index target = eq_rank_of([&](Index j) { return ws_.state[static_cast<std::size_t>(j)] != Bound::Fixed; });
    for (Index j = 0; j < n_ && current < target; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      const Bound held = ws_.state[ju];
      if (held != Bound::Lower && held != Bound::Upper) continue;
      ws_.state[ju] = Bound::Free;
      const Index trial = eq_rank_of([&](Index k) { return ws_.state[static_cast<std::size_t>(k)] == Bound::Free; });
      if (trial > current) {
        current = trial;
      } else {
        ws_.state[ju] = held;
      }
    }
    factored_ = false;
  }

  // Number of leading diagonal entries of a column-pivoted R above tol.
  template <class QrMatrix>
  static Index leading_rank(const QrMatrix& qr, double tol) noexcept {
    const Index k = std::min(qr.rows(), qr.cols());
    Index r = 0;
    while (r < k && std::abs(qr(r, r)) > tol) ++r;
    return r;
  }

  void gather_free() noexcept {
    nf_ = 0;
    for (Index j = 0; j < n_; ++j)
      if (ws_.state[static_cast<std::size_t>(j)] == Bound::Free)
        ws_.free_idx[static_cast<std::size_t>(nf_++)] = static_cast<int>(j);
  }


  // QR of E_F^T: its trailing Q columns give the nullspace basis Z, and the
  // same factors yield lambda.  Valid until the working set changes.
  void factor_equalities() noexcept {
    eq_rank_ = 0;
    factored_ = true;
    if (me_ == 0 || nf_ == 0) return;
    if constexpr (!Reference) {
      eq_rank_ = kernel_factor_eft(nf_);
    } else {
      ws_.eft.resize(nf_, me_);
      for (Index k = 0; k < nf_; ++k) ws_.eft.row(k) = ws_.es.col(ws_.free_idx[static_cast<std::size_t>(k)]).transpose();
      ws_.eq_qr.compute(ws_.eft);
      eq_rank_ = leading_rank(ws_.eq_qr.matrixQR(), kRankTol);
      ws_.q = ws_.eq_qr.householderQ();
    }
  }

  // Kernel path: QR of E_F^T (nf x me) in kernel.eq, returns rank(E_F).  When E_F has full
  // row rank the factorisation's only uses (the range and nullspace of E_F^T, and lambda
  // from R) do not depend on the column order, so an unpivoted QR serves, taken when every
  // pivot clears the rank tolerance by 1e4 (the rows are unit, so the tolerance is
  // absolute); otherwise the column-pivoted QR decides the rank as before.
  Index kernel_factor_eft(Index nf) noexcept {
    constexpr double kMargin = 1e4;
    auto& K = ws_.kernel;
    const int nfi = static_cast<int>(nf), me = static_cast<int>(me_);
    load_eft(nf);
    if (nfi >= me) {
      householder_qr(K.eq, nfi, me, K.eq_tau);
      bool clear = true;
      for (int i = 0; i < me && clear; ++i) clear = std::abs(K.eq[i * kLd + i]) > kMargin * kRankTol;
      if (clear) {
        for (int i = 0; i < me; ++i) K.eq_perm[i] = i;
        return me_;
      }
      load_eft(nf);
    }
    colpiv_qr(K.eq, nfi, me, K.eq_tau, K.eq_perm, K.norm_upd, K.norm_dir);
    return kernel_rank(K.eq, std::min(nfi, me), kRankTol);
  }

  // Kernel path: E_F^T (nf x me, scaled rows) into kernel.eq.
  void load_eft(Index nf) noexcept {
    double* eq = ws_.kernel.eq;
    for (Index i = 0; i < me_; ++i) {
      double* col = eq + i * kLd;
      for (Index k = 0; k < nf; ++k) col[k] = ws_.es(i, ws_.free_idx[static_cast<std::size_t>(k)]);
    }
  }

  // v[0..nf) <- Q^T v (forward = true) or Q v, Q the orthogonal factor of E_F^T.
  void apply_eq_q(double* v, bool transpose) const noexcept {
    const auto& K = ws_.kernel;
    const int nf = static_cast<int>(nf_);
    const int size = static_cast<int>(std::min(nf_, me_));
    if (transpose) {
      for (int k = 0; k < size; ++k) apply_householder(K.eq + k * kLd + k + 1, nf - k, K.eq_tau[k], v + k);
    } else {
      for (int k = size - 1; k >= 0; --k) apply_householder(K.eq + k * kLd + k + 1, nf - k, K.eq_tau[k], v + k);
    }
  }

  void compute_residual() noexcept {
    ws_.r.resize(m_);
    if constexpr (!Reference) {  // plain loops: Eigen's gemv set-up costs more at these sizes
      const double* c = pb_.C.data();
      const Index ld = pb_.C.rows();
      double* r = ws_.r.data();
      for (Index i = 0; i < m_; ++i) r[i] = -pb_.d[i];
      // The column loop with m known at compile time for the Solver's task sizes (6-D
      // wrench, 3-D force), so it unrolls; the same operations in the same order.
      if (m_ == 6) {
        add_columns<6>(c, ld, r);
      } else if (m_ == 3) {
        add_columns<3>(c, ld, r);
      } else {
        add_columns<0>(c, ld, r);
      }
    } else {
      if (m_ > 0) ws_.r.noalias() = pb_.C * ws_.x;
      ws_.r -= pb_.d;
    }
  }

  // C's column norms and exactly-zero columns (see run); returns the sum of squares.
  template <int M>
  double column_norms(const double* c) noexcept {
    const Index m = M > 0 ? M : m_;
    double total = 0.0;
    for (Index j = 0; j < n_; ++j) {
      const double* cj = c + j * m;
      double s = 0.0;
      for (Index i = 0; i < m; ++i) s += cj[i] * cj[i];
      total += s;
      const auto ju = static_cast<std::size_t>(j);
      c_col_norm_[ju] = std::sqrt(s);
      bool zero = s == 0.0;
      for (Index i = 0; i < m && zero; ++i) zero = cj[i] == 0.0;
      c_zero_col_[ju] = zero;
    }
    return total;
  }

  // r += C x over the nonzero columns (M > 0: m == M; M == 0: any m).
  template <int M>
  void add_columns(const double* c, Index ld, double* r) const noexcept {
    const Index m = M > 0 ? M : m_;
    for (Index j = 0; j < n_; ++j) {
      const double xj = ws_.x[j];
      if (xj == 0.0 || c_zero_col_[static_cast<std::size_t>(j)]) continue;  // adds exact zeros
      const double* cj = c + j * ld;
      for (Index i = 0; i < m; ++i) r[i] += cj[i] * xj;
    }
  }

  // g = C^T r over the nonzero columns (M as in add_columns).
  template <int M>
  void column_dots(const double* c, Index ld, const double* r) noexcept {
    const Index m = M > 0 ? M : m_;
    for (Index j = 0; j < n_; ++j) {
      const double* cj = c + j * ld;
      double s = 0.0;
      if (!c_zero_col_[static_cast<std::size_t>(j)])  // else s = 0 exactly, as the sum gives
        for (Index i = 0; i < m; ++i) s += cj[i] * r[i];
      ws_.g[j] = s;
    }
  }

  // ------------------------------------------------------------ direction --
  // Minimises 1/2||C (x + p) - d||^2 over p with p_j = 0 on held bounds and
  // E p = 0 (minimum-norm p).  Returns false when p is (numerically) zero.
  bool compute_direction() noexcept {
    if (!factored_) {  // else still valid: the working set has not changed since it was made
      gather_free();
      factor_equalities();
    }
    ws_.p.setZero(n_);
    if (nf_ == 0) return false;
    const Index nz = nf_ - eq_rank_;
    if (nz == 0) return false;
    if constexpr (!Reference) {
      auto& K = ws_.kernel;
      const int nf = static_cast<int>(nf_), m = static_cast<int>(m_), er = static_cast<int>(eq_rank_);
      const int nzi = static_cast<int>(nz);
      for (int i = 0; i < m; ++i) K.rhs[i] = -ws_.r[i];
      // C_F (m x nf) into ls, where C_F Z is formed from it (without equalities a = C_F is
      // read from C itself, see a_column); a row that is zero on the free set gives a zero
      // row of a.
      int nonzero_rows = 0;
      if (me_ > 0) load_cf();
      bool zero_row[kMaxRows];
      for (int i = 0; i < m && me_ > 0; ++i) {  // used only to form C_F Z
        bool z = true;
        for (int k = 0; k < nf && z; ++k) z = K.ls[k * kLd + i] == 0.0;
        zero_row[i] = z;
        nonzero_rows += z ? 0 : 1;
      }
      // a = C_F Z (m x nz), Z = trailing nz columns of Q.  Either Z is formed (nz
      // reflector sweeps, then a product) or each nonzero row of C_F is swept (one
      // sweep per row), whichever is fewer sweeps.
      double* zb = nullptr;
      if (me_ > 0) {
        if (nzi <= nonzero_rows) {
          ws_.q.resize(kMaxVariables, kMaxVariables);  // within its fixed maximum: no allocation
          zb = ws_.q.data();
          for (int c = 0; c < nzi; ++c) {
            double* zc = zb + c * kLd;
            for (int k = 0; k < nf; ++k) zc[k] = 0.0;
            zc[er + c] = 1.0;
            apply_eq_q(zc, false);
          }
          double row[kMaxVariables];
          for (int i = 0; i < m; ++i) {
            if (zero_row[i]) {
              for (int c = 0; c < nzi; ++c) K.ls[c * kLd + i] = 0.0;
              continue;
            }
            for (int k = 0; k < nf; ++k) row[k] = K.ls[k * kLd + i];
            for (int c = 0; c < nzi; ++c) {
              const double* zc = zb + c * kLd;
              double sum = 0.0;
              for (int k = 0; k < nf; ++k) sum += row[k] * zc[k];
              K.ls[c * kLd + i] = sum;
            }
          }
        } else {
          for (int i = 0; i < m; ++i) {
            if (zero_row[i]) {
              for (int c = 0; c < nzi; ++c) K.ls[c * kLd + i] = 0.0;
              continue;
            }
            for (int k = 0; k < nf; ++k) K.v[k] = K.ls[k * kLd + i];
            apply_eq_q(K.v, true);
            for (int c = 0; c < nzi; ++c) K.ls[c * kLd + i] = K.v[er + c];
          }
        }
      }
      kernel_min_norm_least_squares(nzi);  // K.v[er..nf) = y
      if (zb != nullptr) {
        double y[kMaxVariables];
        for (int c = 0; c < nzi; ++c) y[c] = K.v[er + c];
        for (int k = 0; k < nf; ++k) K.v[k] = 0.0;
        for (int c = 0; c < nzi; ++c) {
          const double* zc = zb + c * kLd;
          for (int k = 0; k < nf; ++k) K.v[k] += zc[k] * y[c];
        }
      } else if (me_ > 0) {
        for (int k = 0; k < er; ++k) K.v[k] = 0.0;
        apply_eq_q(K.v, false);
      }
      for (int k = 0; k < nf; ++k) ws_.p[ws_.free_idx[static_cast<std::size_t>(k)]] = K.v[k];
      const double p_inf = inf_norm(ws_.p);
      return p_inf > kStepTol * x_scale_of(ws_.x);
    } else {
      ws_.cf.resize(m_, nf_);
      for (Index k = 0; k < nf_; ++k) ws_.cf.col(k) = pb_.C.col(ws_.free_idx[static_cast<std::size_t>(k)]);
      if (me_ > 0) {
        ws_.a.resize(m_, nz);
        if (m_ > 0) ws_.a.noalias() = ws_.cf * ws_.q.rightCols(nz);
      } else {
        ws_.a = ws_.cf;
      }
      ws_.rhs = -ws_.r;
      min_norm_least_squares();  // ws_.y (nz)
      ws_.vf.resize(nf_);
      if (me_ > 0) {
        ws_.vf.noalias() = ws_.q.rightCols(nz) * ws_.y;
      } else {
        ws_.vf = ws_.y;
      }
      for (Index k = 0; k < nf_; ++k) ws_.p[ws_.free_idx[static_cast<std::size_t>(k)]] = ws_.vf[k];
      const double p_inf = ws_.p.template lpNorm<Eigen::Infinity>();
      return p_inf > kStepTol * x_scale_of(ws_.x);
    }
  }

  // ws_.y = minimum-norm minimiser of ||a y - rhs|| with rank decided by
  // |R_kk| > kRankTol * c_norm.  Column-pivoted QR a P = Q [R11 R12; 0 ~0],
  // then the minimum-norm solution of [R11 R12] w = (Q^T rhs)_1 via a QR of
  // [R11 R12]^T, and y = P w.  Done by hand because Eigen's COD::solve
  // allocates a temporary in the rank-deficient case.
  void min_norm_least_squares() noexcept {
    const Index k = ws_.a.cols();
    ws_.y.setZero(k);
    if (m_ == 0 || k == 0) return;
    const double tol = kRankTol * c_norm_;
    double a_max = 0.0;
    for (Index j = 0; j < k; ++j) a_max = std::max(a_max, ws_.a.col(j).norm());
    if (!(a_max > tol)) return;

    ws_.ls_qr.compute(ws_.a);
    const Index r = leading_rank(ws_.ls_qr.matrixQR(), tol);
    if (r == 0) return;
    ws_.rhs.applyOnTheLeft(ws_.ls_qr.householderQ().adjoint());  // rhs <- Q^T rhs
    ws_.z = ws_.rhs.head(r);
    ws_.w.setZero(k);
    if (r == k) {
      ws_.ls_qr.matrixQR().topLeftCorner(r, r).template triangularView<Eigen::Upper>().solveInPlace(ws_.z);
      ws_.w.head(r) = ws_.z;
    } else {
      ws_.mt = ws_.ls_qr.matrixQR().topRows(r).template triangularView<Eigen::Upper>().transpose();
      ws_.mn_qr.compute(ws_.mt);  // mt = Q2 R2, so [R11 R12] = R2^T Q2^T
      ws_.mn_qr.matrixQR().topLeftCorner(r, r).template triangularView<Eigen::Upper>().transpose().solveInPlace(ws_.z);
      ws_.w.head(r) = ws_.z;
      ws_.w.applyOnTheLeft(ws_.mn_qr.householderQ());
    }
    ws_.y = ws_.ls_qr.colsPermutation() * ws_.w;
  }

  // Kernel path: C_F (m x nf) into kernel.ls.
  void load_cf() noexcept {
    auto& K = ws_.kernel;
    const int nf = static_cast<int>(nf_), m = static_cast<int>(m_);
    for (int k = 0; k < nf; ++k) {
      const double* cj = pb_.C.data() + ws_.free_idx[static_cast<std::size_t>(k)] * m;
      double* lk = K.ls + k * kLd;
      for (int i = 0; i < m; ++i) lk[i] = cj[i];
    }
  }

  // Column j of the reduced least-squares matrix a: kernel.ls, or without equalities
  // (a = C_F) C's own column, so the unpivoted paths need no copy of C_F.
  const double* a_column(int j) const noexcept {
    if (me_ == 0) return pb_.C.data() + ws_.free_idx[static_cast<std::size_t>(j)] * m_;
    return ws_.kernel.ls + j * kLd;
  }

  // Kernel path of min_norm_least_squares on kernel.ls (m x k), right-hand side
  // kernel.rhs; writes y into kernel.v[eq_rank_ .. eq_rank_ + k).  Same rank
  // decision and minimum-norm completion as the reference.
  void kernel_min_norm_least_squares(int k) noexcept {
    auto& K = ws_.kernel;
    double* y = K.v + eq_rank_;
    for (int j = 0; j < k; ++j) y[j] = 0.0;
    const int m = static_cast<int>(m_);
    if (m == 0 || k == 0) return;
    const double tol = kRankTol * c_norm_;
    double a_max = 0.0;
    for (int j = 0; j < k; ++j) {
      // Without equalities a = C_F: the same norms as C's columns, computed once per solve.
      K.norm_upd[j] = me_ == 0 ? c_col_norm_[static_cast<std::size_t>(ws_.free_idx[static_cast<std::size_t>(j)])] : column_norm(K.ls + j * kLd, m);
      a_max = std::max(a_max, K.norm_upd[j]);
    }
    if (!(a_max > tol)) return;
    if (k > m && wide_min_norm(k, tol)) return;
    if (k <= m && tall_full_rank(k, tol)) return;
    if (me_ == 0) load_cf();  // the pivoted QR works in place on a copy

    colpiv_qr(K.ls, m, k, K.ls_tau, K.ls_perm, K.norm_upd, K.norm_dir, true);
    const int r = kernel_rank(K.ls, std::min(m, k), tol);
    if (r == 0) return;
    // rhs <- Q^T rhs; only its head(r) is used, which the reflectors >= r leave alone.
    for (int j = 0; j < r; ++j) apply_householder(K.ls + j * kLd + j + 1, m - j, K.ls_tau[j], K.rhs + j);
    double w[kMaxVariables];
    for (int i = 0; i < r; ++i) w[i] = K.rhs[i];
    if (r == k) {
      upper_solve(K.ls, r, w);
    } else {
      // mt = [R11 R12]^T (k x r) = Q2 R2, so [R11 R12] = R2^T Q2^T; w = Q2 [R2^{-T} b; 0].
      for (int i = 0; i < r; ++i) {
        double* col = K.mn + i * kLd;
        for (int c = 0; c < i; ++c) col[c] = 0.0;
        for (int c = i; c < k; ++c) col[c] = K.ls[c * kLd + i];
      }
      householder_qr(K.mn, k, r, K.mn_tau);
      upper_transpose_solve(K.mn, r, w);
      for (int i = std::max(r, 0); i < k; ++i) w[i] = 0.0;  // r >= 0; said for g++ -Warray-bounds
      for (int j = r - 1; j >= 0; --j) apply_householder(K.mn + j * kLd + j + 1, k - j, K.mn_tau[j], w + j);
    }
    for (int i = 0; i < k; ++i) y[K.ls_perm[i]] = w[i];
  }

  // Wide a (m x k, k > m) of full row rank, as stage 1 of the lexicographic problem always
  // is: a y = rhs is consistent and y is its minimum-norm solution.  One QR of a^T (k x m,
  // unpivoted: with full row rank the order of a's rows does not matter), a^T = Q R, gives it
  // directly, y = Q [R^{-T} rhs; 0], instead of a column-pivoted QR of a and then a QR of
  // [R11 R12]^T.  Taken only when every pivot clears the rank tolerance
  // by kWideMargin, so the refactoring path's rank decision (rank m) is not in doubt;
  // otherwise returns false with kernel.ls untouched and the caller takes that path.
  bool wide_min_norm(int k, double tol) noexcept {
    constexpr double kWideMargin = 1e4;
    auto& K = ws_.kernel;
    const int m = static_cast<int>(m_);
    double* t = K.mn;  // a^T, k x m
    for (int c = 0; c < k; ++c) {
      const double* ac = a_column(c);
      for (int i = 0; i < m; ++i) t[i * kLd + c] = ac[i];
    }
    householder_qr(t, k, m, K.mn_tau);  // full row rank: the row order does not matter
    for (int i = 0; i < m; ++i)
      if (!(std::abs(t[i * kLd + i]) > kWideMargin * tol)) return false;
    double w[kMaxVariables];
    for (int i = 0; i < m; ++i) w[i] = K.rhs[i];
    upper_transpose_solve(t, m, w);
    for (int i = m; i < k; ++i) w[i] = 0.0;
    for (int j = m - 1; j >= 0; --j) apply_householder(t + j * kLd + j + 1, k - j, K.mn_tau[j], w + j);
    double* y = K.v + eq_rank_;
    for (int i = 0; i < k; ++i) y[i] = w[i];
    return true;
  }

  // Tall or square a (m x k, k <= m) of full column rank: the least-squares solution is
  // unique, so column pivoting (which only serves the rank decision) is not needed.  An
  // unpivoted QR of a copy, taken only when every pivot clears the rank tolerance by
  // kWideMargin; otherwise returns false with kernel.ls and kernel.rhs untouched.
  bool tall_full_rank(int k, double tol) noexcept {
    constexpr double kMargin = 1e4;
    auto& K = ws_.kernel;
    const int m = static_cast<int>(m_);
    double* t = K.mn;
    for (int j = 0; j < k; ++j) {
      const double* src = a_column(j);
      double* dst = t + j * kLd;
      for (int i = 0; i < m; ++i) dst[i] = src[i];
    }
    householder_qr(t, m, k, K.mn_tau);
    for (int j = 0; j < k; ++j)
      if (!(std::abs(t[j * kLd + j]) > kMargin * tol)) return false;
    double w[kMaxRows];
    for (int i = 0; i < m; ++i) w[i] = K.rhs[i];
    for (int j = 0; j < k; ++j) apply_householder(t + j * kLd + j + 1, m - j, K.mn_tau[j], w + j);
    upper_solve(t, k, w);
    double* y = K.v + eq_rank_;
    for (int i = 0; i < k; ++i) y[i] = w[i];
    return true;
  }

  // Largest alpha in [0, 1] keeping the free variables in the box; block gets
  // the first bound hit (ties: larger |p_i| normally, smallest index under Bland).
  double ratio_test(bool bland, int& block) const noexcept {
    const double p_inf = inf_norm(ws_.p);
    const double ignore = kDirectionTol * p_inf;
    double alpha = 1.0;
    double block_p = 0.0;
    block = -1;
    for (Index k = 0; k < nf_; ++k) {
      const int j = ws_.free_idx[static_cast<std::size_t>(k)];
      const double pj = ws_.p[j];
      if (std::abs(pj) <= ignore) continue;
      double t;
      if (pj < 0.0 && std::isfinite(pb_.lo[j])) {
        t = (pb_.lo[j] - ws_.x[j]) / pj;
      } else if (pj > 0.0 && std::isfinite(pb_.hi[j])) {
        t = (pb_.hi[j] - ws_.x[j]) / pj;
      } else {
        continue;
      }
      t = std::max(t, 0.0);
      const bool better = block < 0 ? t < alpha
                                    : (t < alpha || (t == alpha && !bland && std::abs(pj) > block_p));
      if (better) {
        alpha = t;
        block = j;
        block_p = std::abs(pj);
      }
    }
    return alpha;
  }

  void take_step(double alpha, int block) noexcept {
    for (Index k = 0; k < nf_; ++k) {
      const int j = ws_.free_idx[static_cast<std::size_t>(k)];
      ws_.x[j] = std::min(std::max(ws_.x[j] + alpha * ws_.p[j], pb_.lo[j]), pb_.hi[j]);
    }
    if (block >= 0) {
      const bool lower = ws_.p[block] < 0.0;
      ws_.x[block] = lower ? pb_.lo[block] : pb_.hi[block];
      ws_.state[static_cast<std::size_t>(block)] = lower ? Bound::Lower : Bound::Upper;
      factored_ = false;
    }
  }

  // ---------------------------------------------------------- multipliers --
  // g = C^T r; lambda solves E_F^T lambda = g_F in least squares (unique on
  // E^T lambda because the working set is independent); mu = g - E^T lambda.
  void compute_multipliers() noexcept {
    ws_.g.resize(n_);
    if constexpr (!Reference) {
      const double* c = pb_.C.data();
      const Index ld = pb_.C.rows();
      const double* r = ws_.r.data();
      if (m_ == 6) {  // as in compute_residual
        column_dots<6>(c, ld, r);
      } else if (m_ == 3) {
        column_dots<3>(c, ld, r);
      } else {
        column_dots<0>(c, ld, r);
      }
    } else if (m_ > 0) {
      ws_.g.noalias() = pb_.C.transpose() * ws_.r;
    } else {
      ws_.g.setZero();
    }
    ws_.lam.setZero(me_);
    if constexpr (!Reference) {
      if (me_ > 0 && nf_ > 0 && eq_rank_ > 0) {
        auto& K = ws_.kernel;
        const int nf = static_cast<int>(nf_), er = static_cast<int>(eq_rank_);
        for (int k = 0; k < nf; ++k) K.v[k] = ws_.g[ws_.free_idx[static_cast<std::size_t>(k)]];
        apply_eq_q(K.v, true);
        upper_solve(K.eq, er, K.v);
        for (int i = 0; i < er; ++i) ws_.lam[K.eq_perm[i]] = K.v[i];
      }
    } else if (me_ > 0 && nf_ > 0 && eq_rank_ > 0) {
      ws_.vf.resize(nf_);
      for (Index k = 0; k < nf_; ++k) ws_.vf[k] = ws_.g[ws_.free_idx[static_cast<std::size_t>(k)]];
      ws_.w.resize(nf_);
      ws_.w.noalias() = ws_.q.transpose() * ws_.vf;
      ws_.z = ws_.w.head(eq_rank_);
      ws_.eq_qr.matrixQR().topLeftCorner(eq_rank_, eq_rank_).template triangularView<Eigen::Upper>().solveInPlace(ws_.z);
      ws_.w.setZero(me_);
      ws_.w.head(eq_rank_) = ws_.z;
      ws_.lam = ws_.eq_qr.colsPermutation() * ws_.w;
    }
    ws_.etl.resize(n_);
    if (me_ > 0) {
      ws_.etl.noalias() = ws_.es.transpose() * ws_.lam;
    } else {
      ws_.etl.setZero();
    }
    ws_.mu = ws_.g - ws_.etl;
  }

  double g_scale() const noexcept {
    const double x2 = n_ > 0 ? ws_.x.norm() : 0.0;
    return c_norm_ * (c_norm_ * x2 + d_norm_);
  }

  static double wrong_sign(Bound b, double mu) noexcept {
    if (b == Bound::Lower) return -mu;
    if (b == Bound::Upper) return mu;
    return -kInf;
  }

  // Bound to release, or -1 when all held multipliers have the right sign.
  int choose_release(bool bland) const noexcept {
    const double tol = kMultiplierTol * g_scale();
    int best = -1;
    double best_v = tol;
    for (Index j = 0; j < n_; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (ws_.no_release[ju]) continue;
      const double v = wrong_sign(ws_.state[ju], ws_.mu[j]);
      if (!(v > tol)) continue;
      if (bland) return static_cast<int>(j);
      if (v > best_v) {
        best_v = v;
        best = static_cast<int>(j);
      }
    }
    return best;
  }

  // A bound held with a wrong-sign multiplier that the relative test above calls zero, but
  // whose release could lower the objective by more than kGapTol of its scale (v times the
  // distance to the other bound bounds that decrease) and whose multiplier exceeds the
  // rounding of the gradient at x: far from the origin (a warm start on a bound 1e7 away
  // along a near-null direction) g_scale grows with |x| and hides it.
  int gap_release(bool bland) const noexcept {
    const double gain_tol = kGapTol * ws_.r.squaredNorm();
    constexpr double eps = std::numeric_limits<double>::epsilon();
    const double gamma = static_cast<double>(n_ + 2) * eps;
    double e[kMaxRows];
    bool e_ready = false;
    int best = -1;
    double best_gain = 0.0;
    for (Index j = 0; j < n_; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (ws_.no_release[ju]) continue;
      const Bound b = ws_.state[ju];
      if (b != Bound::Lower && b != Bound::Upper) continue;
      const double v = wrong_sign(b, ws_.mu[j]);
      if (!(v > 0.0)) continue;
      const double gain = v * (pb_.hi[j] - pb_.lo[j]);
      if (!(gain > gain_tol)) continue;
      if (!e_ready) {
        for (Index i = 0; i < m_; ++i) {
          double s = std::abs(pb_.d[i]) + std::abs(ws_.r[i]);
          for (Index k = 0; k < n_; ++k) s += std::abs(pb_.C(i, k) * ws_.x[k]);
          e[i] = s;
        }
        e_ready = true;
      }
      double noise = 0.0;
      for (Index i = 0; i < m_; ++i) noise += std::abs(pb_.C(i, j)) * e[i];
      for (Index i = 0; i < me_; ++i) noise += std::abs(ws_.es(i, j) * ws_.lam[i]);
      if (!(v > kGapNoise * gamma * noise)) continue;
      if (bland) return static_cast<int>(j);
      if (gain > best_gain) {
        best_gain = gain;
        best = static_cast<int>(j);
      }
    }
    return best;
  }

  // --------------------------------------------------------------- output --
  Status finish(Status status, Result& res) const noexcept {
    res.status = status;
    res.x = ws_.x;
    res.active.fill(Bound::Free);
    std::copy_n(ws_.state.begin(), n_, res.active.begin());
    res.residual = ws_.r;
    res.objective = 0.5 * ws_.r.squaredNorm();
    res.multipliers.resize(n_);
    res.stationarity = 0.0;
    res.sign_violation = 0.0;
    for (Index j = 0; j < n_; ++j) {
      const Bound b = ws_.state[static_cast<std::size_t>(j)];
      if (b == Bound::Free) {
        res.multipliers[j] = 0.0;
        res.stationarity = std::max(res.stationarity, std::abs(ws_.mu[j]));
      } else {
        res.multipliers[j] = ws_.mu[j];
        res.sign_violation = std::max(res.sign_violation, wrong_sign(b, ws_.mu[j]));
      }
    }
    res.lambda = ws_.lam.cwiseProduct(ws_.row_scale);
    res.bound_violation = bound_violation_of(ws_.x);
    res.equality_residual = equality_residual_of(ws_.x);
    return status;
  }

  const Problem& pb_;
  Workspace& ws_;
  Index n_ = 0, m_ = 0, me_ = 0;
  Index nf_ = 0;       // number of free variables (ws_.free_idx)
  Index eq_rank_ = 0;  // numerical rank of E_F
  bool factored_ = false;
  double c_norm_ = 0.0, d_norm_ = 0.0;
  std::array<double, kMaxVariables> c_col_norm_{};  // ||C e_j|| (kernel path; C_F's column norms when me = 0)
  std::array<bool, kMaxVariables> c_zero_col_{};    // C e_j == 0 exactly (kernel path)
};

template <class Tag, bool Reference = false>
Status solve_impl(const Problem& problem, const Vector& x0, const Bound* warm_active, Workspace& workspace,
                  Result& result, int max_iterations) noexcept {
  ActiveSetSolver<Tag, Reference> solver(problem, workspace);
  return solver.run(x0, warm_active, result, max_iterations);
}

template <class Tag, bool Reference = false>
Status solve_box_impl(const Problem& problem, const Bound* warm_active, Workspace& workspace, Result& result,
                      int max_iterations) noexcept {
  if (problem.E.rows() != 0 || problem.f.size() != 0) {
    result.x.resize(0);
    return mark_invalid(result);
  }
  const Eigen::Index n = problem.C.cols();
  workspace.x_start.setZero(n);
  if (problem.lo.size() == n && problem.hi.size() == n) {  // else solve() reports the mismatch
    for (Eigen::Index j = 0; j < n; ++j) {
      const double l = problem.lo[j], h = problem.hi[j];
      double v = 0.0;
      if (warm_active != nullptr) {
        if (warm_active[j] == Bound::Lower && std::isfinite(l)) v = l;
        if (warm_active[j] == Bound::Upper && std::isfinite(h)) v = h;
      }
      // NaN or inverted bounds are rejected by solve(); only keep v finite here.
      if (v < l) v = l;
      if (v > h) v = h;
      workspace.x_start[j] = std::isfinite(v) ? v : 0.0;
    }
  }
  return solve_impl<Tag, Reference>(problem, workspace.x_start, warm_active, workspace, result, max_iterations);
}

}  // namespace detail
}  // namespace ftforce::bvls
