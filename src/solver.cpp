// solver.cpp — the solve path: state (kinematics, torques, P), the reduced Pk of a fault,
// and the three allocation strategies. Everything after construction is noexcept and
// allocation-free: buffers are fixed-capacity Eigen types held in the Solver. With the
// build option FTFORCE_EIGEN_NO_MALLOC (EIGEN_RUNTIME_NO_MALLOC), set_state and solve run
// with Eigen's heap guard off (any Eigen allocation asserts where eigen_assert is active,
// i.e. in a build without NDEBUG), restoring the caller's setting on return.
//
// Rank decisions (documented contract, the property tests check them against JacobiSVD):
//   P  = pinv(J_task^T): singular values <= rank_tolerance * s_max dropped.
//   Pk = the healthy columns of P: singular values <= max(rank_tolerance * s_max(Pk),
//        1e-13 * s_max(P)) dropped (the second term: what is left of a column after a
//        fault can be rounding noise of P, which must not count as rank).
// Fast paths (same decisions, fewer flops): both pseudo-inverses are first tried through the
// small symmetric positive definite system, k = min(rows, cols):
//   P:  A = J J^T (m <= nt, P = A^-1 J) or A = J^T J (nt < m, P = J A^-1);
//   Pk: G = Pk^T Pk (h < m, pinv = G^-1 Pk^T) or G = Pk Pk^T (h > m, pinv = Pk^T G^-1);
//       a square Pk (h = m) is inverted by LU instead (see fast_reduce).
// Cholesky (LLT) of A, then its explicit inverse, and the condition estimate
//   c = trace(A) * trace(A^-1), with kappa(A) <= c <= k^2 kappa(A), kappa(A) = kappa(M)^2.
// The fast result is used only when the Cholesky succeeds and
//   c <= kFastCondition (1e6: kappa(M) <= 1e3, so the normal equations lose at most ~6
//        digits of the 16 and agree with the SVD to ~1e-10 relative), and
//   c * (kRankMargin * rank_tolerance)^2 < 1: every singular value exceeds the tolerance
//        by the margin, so the SVD would keep all k of them (full rank) as well; for Pk also
//   1 / trace(G^-1) > (kRankMargin * 1e-13 * ||P||_F)^2: s_min(Pk)^2 >= 1/trace(G^-1) and
//        ||P||_F >= s_max(P), so the noise floor cannot drop a singular value either.
// Otherwise (near a singularity, rank deficient, or tolerance-sensitive) the SVD decides,
// exactly as before. tests/test_realtime.cpp checks both paths agree on random and
// near-singular poses.
#include "ftforce/solver.hpp"

#include "workers_alive.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace ftforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative size of rounding noise in the entries of P (a few hundred ulps).
constexpr double kNoiseFloor = 1e-13;
// Largest condition estimate trace(A) trace(A^-1) of a normal-equation system accepted by
// the fast paths, and the margin by which its singular values must clear a rank threshold.
constexpr double kFastCondition = 1e6;
constexpr double kRankMargin = 4.0;
// Largest 2-norm condition bound k * kappa_1 of a square Pk inverted by LU (no squaring).
constexpr double kFastConditionLu = 1e8;
// A warm-started answer farther than kWarmReach times the problem's own scale from the
// origin is not kept (Solver::warm_answer_holds), nor one whose residual exceeds doing
// nothing's by more than kWarmSlack (relative).
constexpr double kWarmReach = 100.0;
constexpr double kWarmSlack = 1e-12;

// Eigen's heap guard around the solve path (FTFORCE_EIGEN_NO_MALLOC builds only). Eigen keeps
// one flag for the whole process, so the guard is set only while no worker thread runs: with
// workers, one thread's restore would undo another's guard, or trip a thread that allocates
// in its set-up (the flag left false after a parallel sweep, an assertion in the next test).
struct NoMallocScope {
#ifdef FTFORCE_EIGEN_NO_MALLOC
  bool active = workers_alive() == 0;
  bool previous = Eigen::internal::is_malloc_allowed();
  NoMallocScope() noexcept {
    if (active) Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoMallocScope() {
    if (active) Eigen::internal::set_is_malloc_allowed(previous);
  }
#endif
  NoMallocScope(const NoMallocScope&) = delete;
  NoMallocScope& operator=(const NoMallocScope&) = delete;
#ifndef FTFORCE_EIGEN_NO_MALLOC
  NoMallocScope() noexcept = default;
#endif
};

// Inverse of the SPD matrix `a` (k x k, k <= 6) by Cholesky, a = L L^T, a^-1 = L^-T L^-1,
// written out for these small sizes (Eigen's dynamic-size LLT and triangular solves cost
// several times more here). Returns the condition estimate trace(a) * trace(a^-1), or +inf
// when a pivot is not positive (a is not numerically positive definite).
// The body is instantiated for each k = K (the loops' bounds known at compile time, so they
// unroll); the arithmetic and its order are the same for every K.
template <int K, class Square>
double spd_inverse_fixed(const Square& a, Square& inverse) noexcept {
  constexpr int k = K;
  double l[kMaxTask][kMaxTask];   // L, lower triangle
  double li[kMaxTask][kMaxTask];  // L^-1, lower triangle
  double trace = 0.0;
  for (int j = 0; j < k; ++j) {
    trace += a(j, j);
    double d = a(j, j);
    for (int p = 0; p < j; ++p) d -= l[j][p] * l[j][p];
    if (!(d > 0.0)) return kInf;
    const double ljj = std::sqrt(d);
    l[j][j] = ljj;
    const double inv = 1.0 / ljj;
    for (int i = j + 1; i < k; ++i) {
      double v = a(i, j);
      for (int p = 0; p < j; ++p) v -= l[i][p] * l[j][p];
      l[i][j] = v * inv;
    }
  }
  for (int j = 0; j < k; ++j) {  // L^-1 by forward substitution, column by column
    li[j][j] = 1.0 / l[j][j];
    for (int i = j + 1; i < k; ++i) {
      double v = 0.0;
      for (int p = j; p < i; ++p) v -= l[i][p] * li[p][j];
      li[i][j] = v / l[i][i];
    }
  }
  inverse.resize(k, k);
  double trace_inverse = 0.0;
  for (int c = 0; c < k; ++c) {  // a^-1 = L^-T L^-1, symmetric
    for (int r = c; r < k; ++r) {
      double v = 0.0;
      for (int p = r; p < k; ++p) v += li[p][r] * li[p][c];
      inverse(r, c) = v;
      inverse(c, r) = v;
    }
    trace_inverse += inverse(c, c);
  }
  const double c = trace * trace_inverse;
  return std::isfinite(c) && c > 0.0 ? c : kInf;
}

template <class Square>
double spd_inverse(const Square& a, Square& inverse) noexcept {
  static_assert(kMaxTask == 6, "spd_inverse dispatches k = 1..6");
  switch (a.rows()) {
    case 1: return spd_inverse_fixed<1>(a, inverse);
    case 2: return spd_inverse_fixed<2>(a, inverse);
    case 3: return spd_inverse_fixed<3>(a, inverse);
    case 4: return spd_inverse_fixed<4>(a, inverse);
    case 5: return spd_inverse_fixed<5>(a, inverse);
    case 6: return spd_inverse_fixed<6>(a, inverse);
    default: return kInf;
  }
}

// Inverse of the square matrix `a` (k x k, k <= 6) by LU with partial pivoting, written out
// for these small sizes. Returns the 1-norm condition number ||a||_1 ||a^-1||_1 of the
// computed inverse, or +inf when a pivot is zero (a singular).
template <int K, class Square, class Inverse>
double square_inverse_fixed(const Square& a, Inverse& inverse, double& inverse_norm_1) noexcept {
  constexpr int k = K;  // as spd_inverse_fixed: unrolled, same arithmetic for every K
  double lu[kMaxTask][kMaxTask];
  int perm[kMaxTask];
  double a_norm = 0.0;
  for (int c = 0; c < k; ++c) {
    double column = 0.0;
    for (int r = 0; r < k; ++r) {
      lu[r][c] = a(r, c);
      column += std::abs(a(r, c));
    }
    a_norm = std::max(a_norm, column);
  }
  for (int r = 0; r < k; ++r) perm[r] = r;
  for (int j = 0; j < k; ++j) {
    int pivot = j;
    for (int r = j + 1; r < k; ++r) {
      if (std::abs(lu[r][j]) > std::abs(lu[pivot][j])) pivot = r;
    }
    if (!(lu[pivot][j] != 0.0)) return kInf;
    if (pivot != j) {
      for (int c = 0; c < k; ++c) std::swap(lu[j][c], lu[pivot][c]);
      std::swap(perm[j], perm[pivot]);
    }
    const double inv = 1.0 / lu[j][j];
    for (int r = j + 1; r < k; ++r) {
      const double f = lu[r][j] * inv;
      lu[r][j] = f;
      for (int c = j + 1; c < k; ++c) lu[r][c] -= f * lu[j][c];
    }
  }
  inverse.resize(k, k);
  double inverse_norm = 0.0;
  for (int c = 0; c < k; ++c) {  // column c of a^-1: solve L U x = P e_c
    double x[kMaxTask];
    for (int r = 0; r < k; ++r) {
      double v = perm[r] == c ? 1.0 : 0.0;
      for (int p = 0; p < r; ++p) v -= lu[r][p] * x[p];
      x[r] = v;
    }
    for (int r = k - 1; r >= 0; --r) {
      double v = x[r];
      for (int p = r + 1; p < k; ++p) v -= lu[r][p] * x[p];
      x[r] = v / lu[r][r];
    }
    double column = 0.0;
    for (int r = 0; r < k; ++r) {
      inverse(r, c) = x[r];
      column += std::abs(x[r]);
    }
    inverse_norm = std::max(inverse_norm, column);
  }
  inverse_norm_1 = inverse_norm;
  const double c = a_norm * inverse_norm;
  return std::isfinite(c) && c > 0.0 ? c : kInf;
}

// Also gives ||a^-1||_1 (inverse_norm_1), valid when the result is finite.
template <class Square, class Inverse>
double square_inverse(const Square& a, Inverse& inverse, double& inverse_norm_1) noexcept {
  switch (a.rows()) {
    case 1: return square_inverse_fixed<1>(a, inverse, inverse_norm_1);
    case 2: return square_inverse_fixed<2>(a, inverse, inverse_norm_1);
    case 3: return square_inverse_fixed<3>(a, inverse, inverse_norm_1);
    case 4: return square_inverse_fixed<4>(a, inverse, inverse_norm_1);
    case 5: return square_inverse_fixed<5>(a, inverse, inverse_norm_1);
    case 6: return square_inverse_fixed<6>(a, inverse, inverse_norm_1);
    default: return kInf;
  }
}

// A = J J^T for J (M x nt, column-major, leading dimension M) into a (M x M, leading
// dimension M), the sum over J's columns in order; M known at compile time so the M x M
// accumulation unrolls (Eigen's product of these small dynamic-size matrices costs more).
template <int M>
void gram_by_rows(const double* j, int nt, double* a) noexcept {
  double acc[M][M] = {};
  for (int c = 0; c < nt; ++c) {
    const double* jc = j + c * M;
    for (int c2 = 0; c2 < M; ++c2)
      for (int r = 0; r < M; ++r) acc[c2][r] += jc[r] * jc[c2];
  }
  for (int c2 = 0; c2 < M; ++c2)
    for (int r = 0; r < M; ++r) a[c2 * M + r] = acc[c2][r];
}

// P = A^-1 J for A^-1 (M x M) and J (M x nt), both column-major with leading dimension M.
template <int M>
void solve_by_rows(const double* ai, const double* j, int nt, double* p) noexcept {
  for (int c = 0; c < nt; ++c) {
    double acc[M] = {};
    for (int l = 0; l < M; ++l) {
      const double jl = j[c * M + l];
      for (int i = 0; i < M; ++i) acc[i] += ai[l * M + i] * jl;
    }
    for (int i = 0; i < M; ++i) p[c * M + i] = acc[i];
  }
}

// The two above for M = rows (1..kMaxTask); false for any other size.
bool gram_by_rows(int rows, const double* j, int nt, double* a) noexcept {
  switch (rows) {
    case 1: gram_by_rows<1>(j, nt, a); return true;
    case 2: gram_by_rows<2>(j, nt, a); return true;
    case 3: gram_by_rows<3>(j, nt, a); return true;
    case 4: gram_by_rows<4>(j, nt, a); return true;
    case 5: gram_by_rows<5>(j, nt, a); return true;
    case 6: gram_by_rows<6>(j, nt, a); return true;
    default: return false;
  }
}

bool solve_by_rows(int rows, const double* ai, const double* j, int nt, double* p) noexcept {
  switch (rows) {
    case 1: solve_by_rows<1>(ai, j, nt, p); return true;
    case 2: solve_by_rows<2>(ai, j, nt, p); return true;
    case 3: solve_by_rows<3>(ai, j, nt, p); return true;
    case 4: solve_by_rows<4>(ai, j, nt, p); return true;
    case 5: solve_by_rows<5>(ai, j, nt, p); return true;
    case 6: solve_by_rows<6>(ai, j, nt, p); return true;
    default: return false;
  }
}

bool all_finite(const auto& v) noexcept { return v.allFinite(); }
// True when v's squared norm is finite (so are its entries and its norm).
bool finite_norm(const auto& v) noexcept { return std::isfinite(v.squaredNorm()); }

bool no_nan(const auto& v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) return false;
  }
  return true;
}

// Tolerance for "inside a limit": relative to the size of the limit, so that values
// computed to rounding accuracy are not flagged.
double bound_tolerance(double bound) noexcept {
  return kBoundTolerance * (1.0 + (std::isfinite(bound) ? std::abs(bound) : 0.0));
}

// Pseudo-inverse from a thin SVD A = U S V^T: A^+ = V S^+ U^T, singular values at or
// below `threshold` (absolute) dropped. Returns the rank.
template <class Svd, class Out>
int pinv_from_svd(const Svd& svd, double threshold, Out& out) noexcept {
  const auto& s = svd.singularValues();
  const auto& u = svd.matrixU();
  const auto& v = svd.matrixV();
  out.setZero(v.rows(), u.rows());
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!(s[i] > threshold && s[i] > 0.0)) break;  // sorted decreasing
    const double inverse = 1.0 / s[i];
    for (Eigen::Index c = 0; c < u.rows(); ++c) {
      const double scaled = u(c, i) * inverse;
      for (Eigen::Index r = 0; r < v.rows(); ++r) out(r, c) += v(r, i) * scaled;
    }
    ++rank;
  }
  return rank;
}

}  // namespace

const char* to_string(Strategy strategy) noexcept {
  switch (strategy) {
    case Strategy::RobotFirst: return "robot_first";
    case Strategy::HumanFirst: return "human_first";
    case Strategy::Optimal: return "optimal";
  }
  return "?";
}

std::optional<Strategy> strategy_from_string(const char* name) noexcept {
  for (Strategy s : {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}) {
    if (std::strcmp(name, to_string(s)) == 0) return s;
  }
  return std::nullopt;
}

const char* to_string(Prefer prefer) noexcept { return prefer == Prefer::Robot ? "robot" : "human"; }

const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::Ok: return "ok";
    case Status::Degraded: return "degraded";
    case Status::IterationLimit: return "iteration_limit";
    case Status::OverTorqueLimit: return "over_torque_limit";
    case Status::InvalidInput: return "invalid_input";
    case Status::InfeasibleBeforeFault: return "infeasible_before_fault";
    case Status::NoState: return "no_state";
    case Status::ForceUnreachable: return "force_unreachable";
  }
  return "?";
}

Solver::Solver(Chain chain, const ForceTask& task, const SolverOptions& options)
    : chain_(std::move(chain)), task_(resolve_task(chain_, task)), options_(options) {
  n_ = chain_.dof();
  m_ = static_cast<int>(task_.components.size());
  nt_ = static_cast<int>(task_.joints.size());
  for (int i = 0; i < m_; ++i) rows_[static_cast<std::size_t>(i)] = static_cast<int>(task_.components[static_cast<std::size_t>(i)]);
  for (int i = 0; i < nt_; ++i) columns_[static_cast<std::size_t>(i)] = task_.joints[static_cast<std::size_t>(i)];
  weights_.setOnes(m_);
  for (std::size_t i = 0; i < task_.weights.size(); ++i) {
    weights_[static_cast<Eigen::Index>(i)] = task_.weights[i];
    weighted_ = weighted_ || task_.weights[i] != 1.0;
  }

  torque_min_.setConstant(nt_, -kInf);
  torque_max_.setConstant(nt_, kInf);
  if (!options_.no_torque_limits) {
    const bool custom = options_.torque_min.size() > 0 || options_.torque_max.size() > 0;
    if (custom) {
      if (options_.torque_min.size() != nt_ || options_.torque_max.size() != nt_) {
        throw std::invalid_argument("torque_limit: min and max need " + std::to_string(nt_) +
                                    " values each (one per task joint)");
      }
      for (int i = 0; i < nt_; ++i) {
        const double lo = options_.torque_min[i], hi = options_.torque_max[i];
        if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
          throw std::invalid_argument("torque_limit: joint " + std::to_string(columns_[static_cast<std::size_t>(i)] + 1) +
                                      " has min > max or NaN");
        }
      }
      torque_min_ = options_.torque_min;
      torque_max_ = options_.torque_max;
    } else {
      for (int i = 0; i < nt_; ++i) {
        const Joint& joint = chain_.joint(columns_[static_cast<std::size_t>(i)]);
        torque_min_[i] = joint.torque_min;
        torque_max_[i] = joint.torque_max;
      }
    }
  }
  for (int i = 0; i < nt_; ++i) {
    any_torque_limit_ = any_torque_limit_ || std::isfinite(torque_min_[i]) || std::isfinite(torque_max_[i]);
  }
  // What "outside a limit" means, per joint, once (set_state and finish test it per call).
  torque_floor_.resize(nt_);
  torque_ceiling_.resize(nt_);
  for (int i = 0; i < nt_; ++i) {
    torque_floor_[i] = torque_min_[i] - bound_tolerance(torque_min_[i]);
    torque_ceiling_[i] = torque_max_[i] + bound_tolerance(torque_max_[i]);
  }
  if (!(options_.jump_tolerance > 0.0)) throw std::invalid_argument("jump_tolerance: must be > 0");
  if (!(options_.tie_tolerance >= 0.0) || !std::isfinite(options_.tie_tolerance)) {
    throw std::invalid_argument("tie_tolerance: must be >= 0 and finite");
  }
  motor_bounded_ = options_.gravity && chain_.has_inertials();
  gravity_.setZero(nt_);
  gravity_valid_ = true;
  // Size every buffer once, here, so that the solve path never has to.
  jacobian_.setZero(6, n_);
  j_task_t_.setZero(m_, nt_);
  p_.setZero(m_, nt_);
  pk_.setZero(m_, nt_);
  pk_pinv_.setZero(nt_, m_);
  tau_.setZero(nt_);
  const int k = std::min(m_, nt_);
  gram_.setZero(k, k);
  gram_inv_.setZero(k, k);
  gram_k_.setZero(k, k);
  gram_k_inv_.setZero(k, k);
  svd_ = Eigen::JacobiSVD<TaskMatrix>(m_, nt_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd_k_ = Eigen::JacobiSVD<TaskMatrix>(m_, nt_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd_condition_ = Eigen::JacobiSVD<TaskMatrix>(m_, nt_, 0);
}

double Solver::condition_number() const noexcept {
  [[maybe_unused]] const NoMallocScope no_malloc;
  if (!has_state_ || rank_ <= 0) return std::numeric_limits<double>::quiet_NaN();
  svd_condition_.compute(j_task_t_, 0);
  const auto& sv = svd_condition_.singularValues();
  return sv[0] / sv[rank_ - 1];
}

double Solver::reduced_condition_number() const noexcept {
  [[maybe_unused]] const NoMallocScope no_malloc;
  if (!reduced_valid_ || h_ == 0 || reduced_rank_ <= 0) return std::numeric_limits<double>::quiet_NaN();
  svd_condition_.compute(pk_, 0);
  const auto& sv = svd_condition_.singularValues();
  return sv[0] / sv[reduced_rank_ - 1];
}

bool Solver::fast_task_pinv() noexcept {
  const bool by_rows = m_ <= nt_;  // J_task (m x nt) of full row rank: A = J J^T
  if (by_rows) {
    gram_.resize(m_, m_);  // storage: column-major, leading dimension = rows
    if (!gram_by_rows(m_, j_task_t_.data(), nt_, gram_.data())) gram_.noalias() = j_task_t_ * j_task_t_.transpose();
  } else {
    gram_.noalias() = j_task_t_.transpose() * j_task_t_;
  }
  const double c = spd_inverse(gram_, gram_inv_);
  const double margin = kRankMargin * task_.rank_tolerance;
  if (!(c <= kFastCondition && c * margin * margin < 1.0)) return false;
  if (by_rows) {
    p_.resize(m_, nt_);  // (J J^T)^-1 J
    if (!solve_by_rows(m_, gram_inv_.data(), j_task_t_.data(), nt_, p_.data())) p_.noalias() = gram_inv_ * j_task_t_;
  } else {
    p_.noalias() = j_task_t_ * gram_inv_;  // J (J^T J)^-1
  }
  rank_ = std::min(m_, nt_);
  return true;
}

void Solver::svd_task_pinv() noexcept {
  // J_task = U S V^T, so J_task^T = V S U^T and P = pinv(J_task^T) = U S^+ V^T.
  svd_.compute(j_task_t_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  // pinv_from_svd builds V S^+ U^T of the matrix it was given (J_task): that is P^T.
  HealthyPinv pt;
  const auto& sv = svd_.singularValues();
  rank_ = pinv_from_svd(svd_, sv.size() > 0 ? task_.rank_tolerance * sv[0] : 0.0, pt);
  p_ = pt.transpose();
  // The largest singular value of P is 1 / (smallest kept one of J_task): the scale of
  // the rounding noise in P's entries, which the reduced Pk must not count as rank.
  p_scale_ = rank_ > 0 ? 1.0 / sv[rank_ - 1] : 0.0;
  p_scale_valid_ = true;
}

double Solver::p_largest() noexcept {
  if (!p_scale_valid_) {
    // Fast path: P P^T = A^-1 (m <= nt) or P^T P = A^-1 (nt < m), so s_max(P)^2 is the
    // largest eigenvalue of A^-1 = 1 / the smallest singular value of J_task squared.
    svd_.compute(j_task_t_, 0);
    const auto& sv = svd_.singularValues();
    p_scale_ = rank_ > 0 && sv[rank_ - 1] > 0.0 ? 1.0 / sv[rank_ - 1] : 0.0;
    p_scale_valid_ = true;
  }
  return p_scale_;
}

void Solver::compute_gravity() const noexcept {
  gravity_.setZero(nt_);
  if (motor_bounded_) {
    JointVector g;
    ftforce::gravity_torque(chain_, fk_, g);
    for (int i = 0; i < nt_; ++i) gravity_[i] = g[columns_[static_cast<std::size_t>(i)]];
  }
  gravity_valid_ = true;
}

Status Solver::set_state(const Cooperation& in) noexcept {
  [[maybe_unused]] const NoMallocScope no_malloc;
  has_state_ = false;
  reduced_valid_ = false;
  if (in.q.size() != n_ || !all_finite(in.q)) return Status::InvalidInput;
  if (in.human_force.size() != m_ || !all_finite(in.human_force)) return Status::InvalidInput;
  if (in.human_min.size() != m_ || in.human_max.size() != m_) return Status::InvalidInput;
  if (!no_nan(in.human_min) || !no_nan(in.human_max)) return Status::InvalidInput;
  for (int i = 0; i < m_; ++i) {
    if (in.human_min[i] > in.human_max[i]) return Status::InvalidInput;
  }
  const bool from_force = in.manipulator_force.size() > 0;
  if (from_force) {
    if (in.manipulator_force.size() != m_ || !all_finite(in.manipulator_force)) return Status::InvalidInput;
  } else if (in.torque.size() != nt_ || !all_finite(in.torque)) {
    return Status::InvalidInput;
  }

  forward_kinematics(chain_, in.q, fk_);
  ftforce::jacobian(chain_, fk_, task_.frame, jacobian_);
  for (int c = 0; c < nt_; ++c) {
    for (int r = 0; r < m_; ++r) {
      j_task_t_(r, c) = jacobian_(rows_[static_cast<std::size_t>(r)], columns_[static_cast<std::size_t>(c)]);
    }
  }
  p_scale_valid_ = false;
  p_fast_ = options_.fast_paths && fast_task_pinv();
  if (!p_fast_) svd_task_pinv();
  p_frobenius_ = p_.norm();
  if (from_force) {
    tau_.noalias() = j_task_t_.transpose() * in.manipulator_force;
  } else {
    tau_ = in.torque;
  }
  manipulator_force_.noalias() = p_ * tau_;
  human_force_ = in.human_force;
  human_min_ = in.human_min;
  human_max_ = in.human_max;
  task_force_ = manipulator_force_ + human_force_;

  // G(q) only matters against a finite torque limit; otherwise it is computed when asked for.
  gravity_valid_ = false;
  if (any_torque_limit_) compute_gravity();
  // Finite inputs can still overflow (forces of 1e200 N, links of 1e200 m): refuse a state
  // whose derived quantities, or their squared norms, are not finite, so every norm below is.
  if (!finite_norm(p_) || !finite_norm(tau_) || !finite_norm(manipulator_force_) ||
      !finite_norm(task_force_) || !finite_norm(human_force_) ||
      (any_torque_limit_ && !finite_norm(gravity_))) {
    return Status::InvalidInput;
  }
  // The human must be within the limit before the fault, or no strategy can keep it there.
  human_floor_.resize(m_);
  human_ceiling_.resize(m_);
  for (int i = 0; i < m_; ++i) {
    human_floor_[i] = human_min_[i] - bound_tolerance(human_min_[i]);
    human_ceiling_[i] = human_max_[i] + bound_tolerance(human_max_[i]);
    if (human_force_[i] < human_floor_[i] || human_force_[i] > human_ceiling_[i]) return Status::InfeasibleBeforeFault;
  }
  // Motor torques outside their limits before the fault make the optimal problem
  // infeasible; the paper's strategies ignore limits and still answer.
  prefault_torque_violation_ = 0;
  if (any_torque_limit_) {
    for (int c = 0; c < nt_; ++c) {
      const double motor = gravity_[c] + tau_[c];
      if (motor < torque_floor_[c] || motor > torque_ceiling_[c]) prefault_torque_violation_ |= 1u << c;
    }
  }
  has_state_ = true;  // the warm starts survive: the active sets stay a good first guess
  return Status::Ok;
}

void Solver::forget_warm_starts() noexcept {
  warm_.valid.fill(false);
  warm_robot_.valid.fill(false);
}

bool Solver::fast_reduce() noexcept {
  const double margin = kRankMargin * task_.rank_tolerance;
  const double floor = kRankMargin * kNoiseFloor * p_frobenius_;
  if (h_ == m_) {
    // Square Pk (one fault of a 6-D task on 7 joints, ...): pinv = inverse, by LU, which
    // loses kappa(Pk) and not its square, so it serves up to kappa_1 = 1e8. With
    // kappa_2 <= k kappa_1 and s_min >= 1 / (sqrt(k) ||Pk^-1||_1), the same three tests.
    // Straight into pk_pinv_ (the SVD path overwrites it when this one is not taken).
    double inverse_norm_1 = 0.0;
    const double c1 = square_inverse(pk_, pk_pinv_, inverse_norm_1);
    const double c2 = static_cast<double>(h_) * c1;
    if (!(c2 <= kFastConditionLu && c2 * margin < 1.0)) return false;
    if (!(1.0 > floor * std::sqrt(static_cast<double>(h_)) * inverse_norm_1)) return false;
    return true;
  }
  const bool by_columns = h_ <= m_;  // Pk (m x h) of full column rank: G = Pk^T Pk
  const int k = by_columns ? h_ : m_;
  gram_k_.resize(k, k);
  if (by_columns) {
    gram_k_.noalias() = pk_.transpose() * pk_;
  } else if (!gram_by_rows(m_, pk_.data(), h_, gram_k_.data())) {  // as P's, fixed m
    gram_k_.noalias() = pk_ * pk_.transpose();
  }
  gram_k_inv_.resize(k, k);
  const double c = spd_inverse(gram_k_, gram_k_inv_);
  if (!(c <= kFastCondition && c * margin * margin < 1.0)) return false;
  if (!(1.0 > floor * floor * gram_k_inv_.trace())) return false;
  if (by_columns) {
    pk_pinv_.noalias() = gram_k_inv_ * pk_.transpose();  // (Pk^T Pk)^-1 Pk^T
  } else {
    // Pk^T (Pk Pk^T)^-1 = ((Pk Pk^T)^-1 Pk)^T: spd_inverse's result is exactly symmetric.
    double t[kMaxTask * kMaxDof];
    pk_pinv_.resize(h_, m_);
    if (solve_by_rows(m_, gram_k_inv_.data(), pk_.data(), h_, t)) {
      for (int i = 0; i < m_; ++i)
        for (int k2 = 0; k2 < h_; ++k2) pk_pinv_(k2, i) = t[k2 * m_ + i];
    } else {
      pk_pinv_.noalias() = pk_.transpose() * gram_k_inv_;
    }
  }
  return true;
}

int Solver::reduce(std::uint32_t locked_task_mask) noexcept {
  // P is fixed between set_state calls: a fault set already reduced is reused (the paper's
  // strategies and the optimum of one fault share it).
  if (reduced_valid_ && reduced_mask_ == locked_task_mask) return reduced_rank_;
  h_ = 0;
  for (int c = 0; c < nt_; ++c) {
    if (((locked_task_mask >> c) & 1u) == 0) healthy_[static_cast<std::size_t>(h_++)] = c;
  }
  pk_.resize(m_, h_);
  for (int k = 0; k < h_; ++k) pk_.col(k) = p_.col(healthy_[static_cast<std::size_t>(k)]);
  reduced_mask_ = locked_task_mask;
  reduced_valid_ = true;
  pk_fast_ = false;
  if (h_ == 0) {
    pk_pinv_.resize(0, m_);
    return reduced_rank_ = 0;
  }
  const bool fast = options_.fast_paths && fast_reduce();
  if (fast) {
    pk_fast_ = true;
    return reduced_rank_ = std::min(h_, m_);
  }
  svd_k_.compute(pk_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  // Relative to Pk's own largest singular value, as for P; and never below the noise floor
  // of P's entries, so that a fault which leaves only rounding noise has rank 0.
  const auto& sv = svd_k_.singularValues();
  const double threshold = std::max(task_.rank_tolerance * (sv.size() > 0 ? sv[0] : 0.0), kNoiseFloor * p_largest());
  return reduced_rank_ = pinv_from_svd(svd_k_, threshold, pk_pinv_);
}

Status Solver::solve(const Cooperation& in, const FaultSet& faults, Strategy strategy, Result& out) noexcept {
  const Status s = set_state(in);
  if (s != Status::Ok) {
    out = Result{};
    out.status = s;
    out.strategy = strategy;
    out.faults = faults;
    return s;
  }
  return solve(faults, strategy, out);
}

Status Solver::solve(const FaultSet& faults, Strategy strategy, Result& out) noexcept {
  [[maybe_unused]] const NoMallocScope no_malloc;
  out.strategy = strategy;
  out.faults = faults;
  out.iterations = 0;
  out.jump_at_fault_norm = 0.0;
  out.status = Status::Ok;
  out.human_active = out.torque_active = out.torque_violation = out.human_saturated = 0;
  out.motor_torque_bounded = motor_bounded_;
  if (!has_state_) return out.status = Status::NoState;
  if (!faults.valid() || strategy < Strategy::RobotFirst || strategy > Strategy::Optimal) {
    return out.status = Status::InvalidInput;
  }
  // Locked joints are chain joints; each must be one of the task's force joints.
  std::uint32_t locked = 0;
  std::uint32_t remaining = faults.mask();
  for (int c = 0; c < nt_; ++c) {
    const std::uint32_t bit = 1u << columns_[static_cast<std::size_t>(c)];
    if (remaining & bit) {
      locked |= 1u << c;
      remaining &= ~bit;
    }
  }
  if (remaining != 0) return out.status = Status::InvalidInput;
  out.locked = locked;
  out.rank_after = reduce(locked);

  // dF0 = Pk tau - P tau = -P_k tau_k: the locked joints' share is lost.
  jump0_.setZero(m_);
  for (int c = 0; c < nt_; ++c) {
    if ((locked >> c) & 1u) jump0_.noalias() -= p_.col(c) * tau_[c];
  }
  out.jump_at_fault = jump0_;
  out.jump_at_fault_norm = weighted_norm(jump0_);

  if (strategy == Strategy::Optimal) {
    optimal_strategy(out);
  } else {
    paper_strategy(strategy, out);
  }
  return out.status;
}

void Solver::paper_strategy(Strategy strategy, Result& out) noexcept {
  // Healthy-joint change U (h) and human total force hF' (m), then finish() derives the rest.
  TaskJointVector u(h_);
  TaskVector wanted(m_);  // the human total each strategy asks for, before the limit
  if (strategy == Strategy::RobotFirst) {
    // Eq. (34): U = -pinv(Pk) dF0; Eq. (35): residual r = (I - Pk pinv(Pk)) dF0;
    // Eq. (36) with its sign corrected: the human adds -r, within the limit.
    u.noalias() = -(pk_pinv_ * jump0_);
    TaskVector residual = jump0_;
    residual.noalias() += pk_ * u;
    wanted = human_force_ - residual;
    out.human_force = wanted.cwiseMax(human_min_).cwiseMin(human_max_);
  } else {
    // Eq. (39): the human takes -dF0 within the limit (the saturated change, which is what
    // Eqs. (40)-(42) mean); Eq. (41): the healthy joints take what remains by least squares.
    wanted = human_force_ - jump0_;
    out.human_force = wanted.cwiseMax(human_min_).cwiseMin(human_max_);
    TaskVector remaining = jump0_ + (out.human_force - human_force_);
    u.noalias() = -(pk_pinv_ * remaining);
  }
  for (int i = 0; i < m_; ++i) {
    if (wanted[i] < human_floor_[i] || wanted[i] > human_ceiling_[i]) out.human_saturated |= 1u << i;
  }
  out.torque_change.setZero(nt_);
  for (int k = 0; k < h_; ++k) out.torque_change[healthy_[static_cast<std::size_t>(k)]] = u[k];
  finish(out);
  // These strategies ignore the torque limits: an answer a healthy motor cannot give is not
  // ok, whatever its jump (a locked joint's torque is the brake's, not a motor's).
  if (out.status >= Status::Ok && (out.torque_violation & ~out.locked) != 0) out.status = Status::OverTorqueLimit;
}

// Eq. (32) under the limits: x = [U (h healthy joints); dh (m)], minimise
// ||[Pk I] x + dF0||^2 with box bounds, then break ties lexicographically: among the minimal
// jumps the least human change (prefer robot) or torque change (prefer human), then the least
// change of the other. The variables are scaled to unit columns, x = scale .* y: P's columns
// can be 1e5 times the human's unit columns, and unscaled multipliers would then be judged on
// the wrong scale. A column of Pk that is only rounding noise of P (norm <= 1e-13 s_max(P), a
// joint whose torque cannot move the task force, e.g. a wrist axis through the tool origin in
// a force-only task) is not scaled up: that joint keeps its torque (its change is fixed at
// zero), instead of being taken for an actuator.
//
// The lexicographic optimum is unique in the jump, the first and (with the first fixed) the
// second objective, so it can be reached by shorter routes when they apply, all exact:
//  * prefer robot: solve the robot's box problem R = min ||Pk U + dF0|| over the torque box
//    alone (h variables, no equality). If the human's remainder dh = -dF0 - Pk U fits the
//    human's box, the jump is zero (stage 1 optimal) and R's optimum is a lower bound of
//    stage 2 (R relaxes the human's box) attained by a feasible point, so dh is the stage-2
//    optimum. U is then unique when Pk has full column rank (well conditioned); otherwise
//    stage 3 (min ||U|| subject to Pk U = -dF0 - dh and the box) picks it.
//  * prefer human: if -dF0 fits the human's box, the human alone cancels the jump, U = 0.
//  * the general path (stages 1-3 below) skips stage 3 where the equality fixes the second
//    block: always for prefer human (dh = f - Pk U), and for prefer robot when Pk has full
//    column rank (well conditioned).
void Solver::optimal_strategy(Result& out) noexcept {
  if (prefault_torque_violation_ != 0) {
    out.torque_violation = prefault_torque_violation_;
    out.status = Status::InfeasibleBeforeFault;
    return;
  }
  const int nv = h_ + m_;
  scale_.setOnes(nv);
  pk_scaled_.setZero(m_, h_);
  powerless_ = 0;
  // Powerless: norm <= 1e-13 s_max(P). ||P||_F / sqrt(rank) <= s_max(P) <= ||P||_F decides
  // all but a thin band without s_max(P) itself (an SVD in the fast path).
  const double noise_hi = kNoiseFloor * p_frobenius_;
  const double noise_lo = noise_hi / std::sqrt(static_cast<double>(std::max(rank_, 1)));
  // Also powerless: a column below rank_tolerance times the largest healthy one. The later
  // stages minimise ||scale .* y|| over a block, and bvls judges rank relative to that
  // objective's largest column (bvls::kRankTol = 1e-11): with column scales 1e11 apart it
  // would drop real directions and stop short of the least change. Such a joint needs 1e10
  // times the others' torque for the same force, which the rank decision calls nothing too.
  double largest = 0.0;
  for (int k = 0; k < h_; ++k) largest = std::max(largest, pk_.col(k).norm());
  const double weak = task_.rank_tolerance * largest;
  for (int k = 0; k < h_; ++k) {
    const double norm = pk_.col(k).norm();
    const bool powerless = norm <= noise_lo || norm <= weak || (norm <= noise_hi && !(norm > kNoiseFloor * p_largest()));
    if (powerless) {
      powerless_ |= 1u << k;
    } else {
      scale_[k] = 1.0 / norm;
      pk_scaled_.col(k) = pk_.col(k) * scale_[k];
    }
  }
  if (!pk_fast_ && reduced_rank_ < std::min(h_, m_)) {
    // Rank deficient: the optimum sees Pk as its rank decision left it (the singular values
    // pinv(Pk) drops are zero here too). Otherwise a direction the decision calls null, e.g.
    // two joint axes aligned to 1e-11, still pins the later stages' equality to bvls (whose
    // own rank test keeps it), and the split of the torque between those joints would be
    // wherever the active set's path left it: history, not the least torque change.
    const auto& sv = svd_k_.singularValues();
    const auto& left = svd_k_.matrixU();
    const auto& right = svd_k_.matrixV();
    pk_scaled_.setZero(m_, h_);
    for (int k = 0; k < h_; ++k) {
      if ((powerless_ >> k) & 1u) continue;
      for (int i = 0; i < reduced_rank_; ++i) pk_scaled_.col(k) += (sv[i] * right(k, i) * scale_[k]) * left.col(i);
    }
  }
  lo_.resize(nv);
  hi_.resize(nv);
  for (int k = 0; k < h_; ++k) {
    const int c = healthy_[static_cast<std::size_t>(k)];
    const double motor = gravity_[c] + tau_[c];  // pre-fault, within limits (checked in set_state)
    lo_[k] = std::min(torque_min_[c] - motor, 0.0) / scale_[k];
    hi_[k] = std::max(torque_max_[c] - motor, 0.0) / scale_[k];
    if ((powerless_ >> k) & 1u) lo_[k] = hi_[k] = 0.0;  // keeps its torque
  }
  for (int i = 0; i < m_; ++i) {
    lo_[h_ + i] = std::min(human_min_[i] - human_force_[i], 0.0);
    hi_[h_ + i] = std::max(human_max_[i] - human_force_[i], 0.0);
  }
  int iterations = 0;
  bool capped = false;
  route_start_valid_ = false;
  const bool routed = options_.prefer == Prefer::Robot ? optimal_robot_route(out.locked) : optimal_human_route();
  if (routed) {
    iterations = bvls_result_.iterations;
    capped = bvls_result_.status == bvls::Status::IterationLimit;
  } else {
    const int route_iterations = route_start_valid_ ? bvls_result_.iterations : 0;
    optimal_stages(out.locked, capped, iterations);
    if (iterations >= 0) iterations += route_iterations;
    if (iterations < 0) {
      out.status = Status::InvalidInput;
      return;
    }
  }
  const bvls::Vector& x = x_opt_;  // [U; dh], unscaled
  out.iterations = iterations;
  out.torque_change.setZero(nt_);
  for (int k = 0; k < h_; ++k) out.torque_change[healthy_[static_cast<std::size_t>(k)]] = x[k];
  out.human_force = human_force_ + x.tail(m_);
  out.status = capped ? Status::IterationLimit : Status::Ok;
  finish(out);
  // Which variables sit on a bound (against the original, unfixed bounds).
  for (int k = 0; k < h_; ++k) {
    const int c = healthy_[static_cast<std::size_t>(k)];
    const double motor = gravity_[c] + out.torque[c];
    if (std::abs(motor - torque_min_[c]) <= bound_tolerance(torque_min_[c]) ||
        std::abs(motor - torque_max_[c]) <= bound_tolerance(torque_max_[c])) {
      out.torque_active |= 1u << c;
    }
  }
  const double jump_tol = options_.jump_tolerance * (1.0 + task_force_.norm() + out.jump_at_fault.norm());
  for (int i = 0; i < m_; ++i) {
    if (std::abs(out.human_force[i] - human_min_[i]) <= bound_tolerance(human_min_[i]) ||
        std::abs(out.human_force[i] - human_max_[i]) <= bound_tolerance(human_max_[i])) {
      out.human_active |= 1u << i;
      // At the limit and still short in that component: the human would give more.
      if (std::abs(out.final_jump[i]) > jump_tol) out.human_saturated |= 1u << i;
    }
  }
}

bool Solver::optimal_human_route() noexcept {
  for (int i = 0; i < m_; ++i) {
    const double want = -jump0_[i];
    if (!(want >= lo_[h_ + i] && want <= hi_[h_ + i])) return false;
  }
  x_opt_.setZero(h_ + m_);
  x_opt_.tail(m_) = -jump0_;
  bvls_result_.iterations = 0;
  bvls_result_.status = bvls::Status::Optimal;
  return true;
}

// A warm-started box problem's answer is kept only when it is one a cold start could give:
// optimal (not capped), no worse than doing nothing (y = 0, the cold start, leaves the
// residual -d), and not far out: the active set's path from a stale working set can end at a
// distant minimiser along a near-null direction of the columns (near a singularity, where
// the column scaling changed by orders of magnitude since the set was stored), where the
// rounding of every later stage grows with |y| and the certificate's tolerances with it.
// "Far" is against the problem's own scale: the unconstrained least-norm change u0 =
// pinv(Pk) d (scaled) and |d|; a cold start stays near it. Otherwise the caller solves
// again from the cold start in the same call (docs/architecture.md, "History-free").
bool Solver::warm_answer_holds(bvls::Status s, const bvls::Problem& pb) const noexcept {
  if (s != bvls::Status::Optimal) return false;
  const double d_norm = pb.d.norm();
  if (!(bvls_result_.residual.norm() <= d_norm * (1.0 + kWarmSlack))) return false;
  // The problem's own scale: |y_j| |C e_j| <= |d| for the smallest column, unless columns cancel.
  double smallest = kInf;
  for (Eigen::Index j = 0; j < pb.C.cols(); ++j) {
    const double c = pb.C.col(j).norm();
    if (c > 0.0) smallest = std::min(smallest, c);
  }
  const double natural = d_norm / smallest;
  double reach = 0.0;
  for (Eigen::Index j = 0; j < bvls_result_.x.size(); ++j) reach = std::max(reach, std::abs(bvls_result_.x[j]));
  return reach <= kWarmReach * natural;
}

bool Solver::optimal_robot_route(std::uint32_t locked) noexcept {
  bvls::Problem& pb = problem_;
  const int nv = h_ + m_;
  // First the unconstrained answer: U0 = pinv(Pk) d (robot_first's change), d = -dF0. If U0
  // fits the torque box and the residual r0 = d - Pk U0 the human's box, it is the optimum
  // (zero jump; r0 is the least remainder any U leaves; U0 the least-norm U that leaves it).
  const TaskVector d = -jump0_;
  TaskJointVector u0(h_);
  u0.noalias() = pk_pinv_ * d;
  for (int k = 0; k < h_; ++k) {
    if ((powerless_ >> k) & 1u) u0[k] = 0.0;  // pinv(Pk) already leaves it at rounding level
  }
  bool u0_fits = true;
  for (int k = 0; k < h_; ++k) u0_fits = u0_fits && u0[k] >= lo_[k] * scale_[k] && u0[k] <= hi_[k] * scale_[k];
  if (u0_fits) {
    TaskVector r0 = d;
    r0.noalias() -= pk_ * u0;
    bool r0_fits = true;
    for (int i = 0; i < m_; ++i) {
      const double lo = lo_[h_ + i], hi = hi_[h_ + i];
      const double tol = 1e-12 * (1.0 + std::abs(d[i]) + std::abs(lo) + std::abs(hi));
      r0_fits = r0_fits && r0[i] >= lo - tol && r0[i] <= hi + tol;
      r0[i] = std::clamp(r0[i], lo, hi);
    }
    if (r0_fits) {
      x_opt_.resize(nv);
      x_opt_.head(h_) = u0;
      x_opt_.tail(m_) = r0;
      bvls_result_.iterations = 0;
      bvls_result_.status = bvls::Status::Optimal;
      return true;
    }
  }
  // R: min ||Pk_s y - d|| over the robot's (scaled) box.
  pb.C = pk_scaled_;
  pb.d = d;
  pb.E.resize(0, h_);
  pb.f.resize(0);
  pb.lo = lo_.head(h_);
  pb.hi = hi_.head(h_);
  const int cap = options_.max_iterations > 0 ? options_.max_iterations : -1;
  const bool warm = warm_robot_.valid[locked];
  bvls::Status s = bvls::solve_box(pb, warm ? warm_robot_.active[locked].data() : nullptr, bvls_ws_, bvls_result_, cap);
  int route_iterations = bvls_result_.iterations;
  if (warm && !warm_answer_holds(s, pb)) {
    // The warm start did not pay (see warm_answer_holds): the cold start decides, as for a
    // fresh Solver, in the same buffers.
    s = bvls::solve_box(pb, nullptr, bvls_ws_, bvls_result_, cap);
    route_iterations += bvls_result_.iterations;
  }
  bvls_result_.iterations = route_iterations;
  if (s != bvls::Status::Optimal) return false;  // capped or refused: take the general path
  warm_robot_.active[locked] = bvls_result_.active;
  warm_robot_.valid[locked] = true;
  // The human's remainder must fit the human's box (within rounding of its size).
  TaskVector remainder = pb.d;
  remainder.noalias() -= pb.C * bvls_result_.x;
  bool fits = true;
  for (int i = 0; i < m_; ++i) {
    const double lo = lo_[h_ + i], hi = hi_[h_ + i];
    const double tol = 1e-12 * (1.0 + std::abs(pb.d[i]) + std::abs(lo) + std::abs(hi));
    fits = fits && remainder[i] >= lo - tol && remainder[i] <= hi + tol;
    remainder[i] = std::clamp(remainder[i], lo, hi);
  }
  if (!fits) {
    // The human cannot take all of the remainder: the general path starts from R's answer
    // with the human clipped into the box, which is usually close to the stage-1 optimum.
    route_start_.resize(nv);
    route_start_.head(h_) = bvls_result_.x.head(h_);
    route_start_.tail(m_) = remainder;
    for (int j = 0; j < nv; ++j) {
      bvls::Bound b = j < h_ ? bvls_result_.active[static_cast<std::size_t>(j)] : bvls::Bound::Free;
      if (j >= h_) {
        if (remainder[j - h_] == lo_[j]) b = bvls::Bound::Lower;
        if (remainder[j - h_] == hi_[j]) b = bvls::Bound::Upper;
      }
      route_active_[static_cast<std::size_t>(j)] = b;
    }
    route_start_valid_ = true;
    return false;
  }
  int iterations = bvls_result_.iterations;
  bool stage3 = !(pk_fast_ && reduced_rank_ == h_);
  if (stage3) {
    // U is not fixed by Pk U = d - dh. The least-norm U on that affine set is pinv(Pk) (d - dh)
    // (d - dh = Pk U_R is in the range of Pk); if it fits the box it is stage 3's answer.
    TaskVector target = d - remainder;
    u0.noalias() = pk_pinv_ * target;
    for (int k = 0; k < h_; ++k) {
      if ((powerless_ >> k) & 1u) u0[k] = 0.0;
    }
    bool fits_box = true;
    for (int k = 0; k < h_; ++k) fits_box = fits_box && u0[k] >= lo_[k] * scale_[k] && u0[k] <= hi_[k] * scale_[k];
    if (fits_box) {
      for (int k = 0; k < h_; ++k) bvls_result_.x[k] = u0[k] / scale_[k];
      stage3 = false;
    }
  }
  if (stage3) {
    // Otherwise stage 3 proper: min ||U|| on that affine set within the box.
    // In the unscaled U, as the general path's later stages (see optimal_stages).
    pb.E = pk_scaled_;
    for (int k = 0; k < h_; ++k) pb.E.col(k) /= scale_[k];
    pb.f = pb.d - remainder;
    pb.C.setIdentity(h_, h_);
    pb.d.setZero(h_);
    for (int k = 0; k < h_; ++k) {
      pb.lo[k] = lo_[k] * scale_[k];
      pb.hi[k] = hi_[k] * scale_[k];
    }
    x_stage_ = bvls_result_.x.head(h_).cwiseProduct(scale_.head(h_));
    s = bvls::solve(pb, x_stage_, bvls_result_.active.data(), bvls_ws_, bvls_result_, cap);
    iterations += bvls_result_.iterations;
    if (static_cast<int>(s) < 0) return false;
  }
  x_opt_.resize(nv);
  if (stage3) {
    x_opt_.head(h_) = bvls_result_.x.head(h_);  // already unscaled
  } else {
    x_opt_.head(h_) = bvls_result_.x.head(h_).cwiseProduct(scale_.head(h_));
  }
  x_opt_.tail(m_) = remainder;
  bvls_result_.iterations = iterations;
  return true;
}

void Solver::optimal_stages(std::uint32_t locked, bool& capped, int& iterations) noexcept {
  const int nv = h_ + m_;
  bvls::Problem& pb = problem_;
  pb.lo = lo_;
  pb.hi = hi_;
  pb.C.setZero(m_, nv);
  pb.C.leftCols(h_) = pk_scaled_;
  pb.C.rightCols(m_).setIdentity();
  pb.d = -jump0_;
  if (weighted_) {
    // Stage 1 minimises ||W dF||: the rows of the least-squares problem scaled by W. The
    // later stages keep this as their equality (W is invertible, so the set is the same).
    for (int i = 0; i < m_; ++i) {
      pb.C.row(i) *= weights_[i];
      pb.d[i] *= weights_[i];
    }
  }
  pb.E.resize(0, nv);
  pb.f.resize(0);
  const int cap = options_.max_iterations > 0 ? options_.max_iterations : -1;  // -1: bvls default
  const bool warm = warm_.valid[locked];
  bvls::Status s;
  if (route_start_valid_) {
    s = bvls::solve(pb, route_start_, route_active_.data(), bvls_ws_, bvls_result_, cap);
    iterations = bvls_result_.iterations;
  } else {
    s = bvls::solve_box(pb, warm ? warm_.active[locked].data() : nullptr, bvls_ws_, bvls_result_, cap);
    iterations = bvls_result_.iterations;
    if (warm && !warm_answer_holds(s, pb)) {
      s = bvls::solve_box(pb, nullptr, bvls_ws_, bvls_result_, cap);  // cold, as a fresh Solver
      iterations += bvls_result_.iterations;
    }
  }
  capped = s == bvls::Status::IterationLimit;
  if (static_cast<int>(s) < 0) {
    iterations = -1;
    return;
  }
  warm_.active[locked] = bvls_result_.active;
  warm_.valid[locked] = true;

  // Stages 2 and 3 keep stage 1's jump: its optimum A y = A y1 becomes an equality.
  y1_ = bvls_result_.x;
  y1_active_ = bvls_result_.active;
  const double jump1 = bvls_result_.residual.norm();  // ||W dF|| at stage 1's optimum
  // A variable held at a bound with a nonzero multiplier sits at that bound in every
  // minimiser (the gradient A^T dF is the same for all of them), so it is fixed there:
  // exact, and it keeps later stages from drifting along near-null directions of A.
  // Rounding in the residual is about eps (|d| + |A| |y|); the columns of A are unit.
  const double multiplier_tol = 1e-9 * (1.0 + pb.d.norm() + pb.C.norm() * y1_.norm());
  // Ties within the tolerance (docs/architecture.md): a bound whose multiplier mu would add at
  // most mu (hi - lo) / |dF| <= tie to the jump across its whole range only weakly holds.
  const double tie = options_.tie_tolerance * (1.0 + weighted_norm(task_force_) + weighted_norm(jump0_));
  std::uint32_t fixed = 0, weak = 0;
  for (int j = 0; j < nv; ++j) {
    const bvls::Bound held = bvls_result_.active[static_cast<std::size_t>(j)];
    const double mu = std::abs(bvls_result_.multipliers[j]);
    if (lo_[j] == hi_[j]) {
      fixed |= 1u << j;
    } else if ((held == bvls::Bound::Lower || held == bvls::Bound::Upper) && mu > multiplier_tol) {
      if (mu * (hi_[j] - lo_[j]) <= tie * jump1) {
        weak |= 1u << j;
      } else {
        fixed |= 1u << j;
      }
    }
  }
  // Who gives way first: prefer robot = least human change, prefer human = least torque change.
  const bool human_first_stage = options_.prefer == Prefer::Robot;
  // Stage 3 is implied by the equality when the second block is a function of the first:
  // dh = f - Pk U always; U from dh when Pk has full column rank.
  const bool stage3_implied = !human_first_stage || (pk_fast_ && reduced_rank_ == h_);
  // A near-tie: the minimisers within the tolerance form a set the exact equality shrinks to
  // one end of (stage 1's free columns nearly dependent, or a weakly held bound). Then the
  // later stages run on the rows that stay independent, with the weak bounds free, and their
  // answer is kept if its jump is within the tolerance of stage 1's; else the exact stages.
  // The variables in `mask` held at stage 1's answer, the others in their box.
  // The later stages run on the unscaled x = scale .* y (their objective is the unscaled
  // change, an identity over its block): with the scaled y their objective would be
  // diag(scale), whose columns can be 1e9 apart (a joint barely moving the task force), and
  // bvls's rank test, relative to the largest column, would then drop real directions and
  // stop short of the least change. Their equality keeps stage 1's rows, columns unscaled.
  x1_ = y1_.cwiseProduct(scale_);
  const auto hold_at_y1 = [&](std::uint32_t mask) {
    for (int j = 0; j < nv; ++j) {
      const bool fix = ((mask >> j) & 1u) != 0;
      pb.lo[j] = fix ? x1_[j] : lo_[j] * scale_[j];
      pb.hi[j] = fix ? x1_[j] : hi_[j] * scale_[j];
    }
  };
  const auto unscale_equality = [&]() {
    for (int j = 0; j < nv; ++j) pb.E.col(j) /= scale_[j];
  };
  const bool near_tie = tie > 0.0 && jump1 > 0.0 && (fixed | weak) != 0 && (independent_rows(fixed) || weak != 0);
  if (near_tie) {
    // The later stages replace C and d: stage 1's are kept to measure the answer's jump.
    stage1_c_ = pb.C;
    stage1_d_ = pb.d;
    pb.E.resize(tie_row_count_, nv);
    for (int i = 0; i < tie_row_count_; ++i) pb.E.row(i) = stage1_c_.row(tie_rows_[static_cast<std::size_t>(i)]);
    pb.f.noalias() = pb.E * y1_;
    unscale_equality();
    hold_at_y1(fixed);
    bool relaxed_capped = false;
    later_stages(false, relaxed_capped, iterations);
    tie_residual_ = stage1_d_;
    tie_residual_.noalias() -= stage1_c_ * x_opt_.cwiseQuotient(scale_);
    if (tie_residual_.norm() <= jump1 + tie) {
      capped = capped || relaxed_capped;
      return;
    }
  }
  const bvls::Matrix& stage1 = near_tie ? stage1_c_ : pb.C;  // pb.C is still stage 1's otherwise
  pb.E = stage1;
  pb.f.noalias() = stage1 * y1_;
  unscale_equality();
  hold_at_y1(fixed | weak);
  later_stages(stage3_implied, capped, iterations);
}

void Solver::later_stages(bool stage3_implied, bool& capped, int& iterations) noexcept {
  const int nv = h_ + m_;
  bvls::Problem& pb = problem_;
  const int cap = options_.max_iterations > 0 ? options_.max_iterations : -1;
  const bool human_first_stage = options_.prefer == Prefer::Robot;
  // From stage 1's answer and working set (also after a relaxed attempt: the exact stages
  // then start where they would have without it).
  bvls_result_.x = x1_;
  bvls_result_.active = y1_active_;
  for (int stage = 0; stage < (stage3_implied ? 1 : 2); ++stage) {
    const bool minimise_human = (stage == 0) == human_first_stage;
    const int begin = minimise_human ? h_ : 0;
    const int size = minimise_human ? m_ : h_;
    if (size == 0) continue;
    x_stage_ = bvls_result_.x;
    if (stage == 1) {
      // Fix what stage 2 chose: the other block, exactly at its minimiser.
      const int fixed_begin = minimise_human ? 0 : h_;
      const int fixed_size = minimise_human ? h_ : m_;
      for (int j = fixed_begin; j < fixed_begin + fixed_size; ++j) pb.lo[j] = pb.hi[j] = x_stage_[j];
    }
    // The objective is the change over the block, ||x_block|| (x unscaled).
    pb.C.setZero(size, nv);
    for (int j = 0; j < size; ++j) pb.C(j, begin + j) = 1.0;
    pb.d.setZero(size);
    const bvls::Status s = bvls::solve(pb, x_stage_, bvls_result_.active.data(), bvls_ws_, bvls_result_, cap);
    iterations += bvls_result_.iterations;
    capped = capped || s == bvls::Status::IterationLimit;
    if (static_cast<int>(s) < 0) {
      // Cannot happen for a feasible start; keep the stage's start rather than none.
      bvls_result_.x = x_stage_;
      break;
    }
  }
  x_opt_ = bvls_result_.x;  // x = [U; dh]
}

bool Solver::independent_rows(std::uint32_t fixed) noexcept {
  const int nv = h_ + m_;
  // The rows of stage 1's matrix (still problem_.C) over the columns that may still move, packed.
  int nf = 0;
  for (int j = 0; j < nv; ++j) {
    if (((fixed >> j) & 1u) == 0) ++nf;
  }
  tie_work_.resize(m_, nf);
  for (int j = 0, c = 0; j < nv; ++j) {
    if (((fixed >> j) & 1u) == 0) tie_work_.col(c++) = problem_.C.col(j);
  }
  std::array<double, kMaxTask> left{};  // squared norm of each row's part not yet spanned
  double largest = 0.0;
  for (int i = 0; i < m_; ++i) {
    left[static_cast<std::size_t>(i)] = tie_work_.row(i).squaredNorm();
    largest = std::max(largest, left[static_cast<std::size_t>(i)]);
  }
  largest = std::sqrt(largest);
  // Pivoted modified Gram-Schmidt: take the row with the largest part not yet spanned, until
  // what is left is within the tie tolerance (near-dependent) of the rows taken. The parts are
  // downdated to choose the pivot and recomputed where a decision depends on them.
  std::uint32_t taken = 0;
  tie_row_count_ = 0;
  for (int step = 0; step < m_; ++step) {
    int best = -1;
    for (int i = 0; i < m_; ++i) {
      if (!((taken >> i) & 1u) && (best < 0 || left[static_cast<std::size_t>(i)] > left[static_cast<std::size_t>(best)])) best = i;
    }
    const double best_norm = tie_work_.row(best).norm();
    if (best_norm <= options_.tie_tolerance * largest) {
      // The rest is dependent: to rounding, where the exact stages see the same set, or
      // nearly, where they would pin one end (also below bvls::kRankTol: stage 1 may then
      // stop anywhere on the near-tie, and the exact equality pins that point).
      const double rounding = 64.0 * std::numeric_limits<double>::epsilon() * largest;
      for (int i = 0; i < m_; ++i) {
        if (!((taken >> i) & 1u) && tie_work_.row(i).norm() > rounding) return true;
      }
      return false;
    }
    taken |= 1u << best;
    tie_rows_[static_cast<std::size_t>(tie_row_count_++)] = best;
    tie_work_.row(best) *= 1.0 / best_norm;
    for (int i = 0; i < m_; ++i) {
      if ((taken >> i) & 1u) continue;
      const double c = tie_work_.row(i).dot(tie_work_.row(best));
      tie_work_.row(i) -= c * tie_work_.row(best);
      left[static_cast<std::size_t>(i)] = std::max(left[static_cast<std::size_t>(i)] - c * c, 0.0);
    }
  }
  return false;
}

void Solver::finish(Result& out) noexcept {
  out.torque = tau_ + out.torque_change;
  out.human_change = out.human_force - human_force_;
  // Pk (tau + U): only the healthy columns contribute.
  out.manipulator_force.setZero(m_);
  for (int k = 0; k < h_; ++k) {
    const int c = healthy_[static_cast<std::size_t>(k)];
    out.manipulator_force.noalias() += p_.col(c) * out.torque[c];
  }
  out.final_jump = out.manipulator_force + out.human_force - task_force_;
  out.final_jump_norm = weighted_norm(out.final_jump);
  if (any_torque_limit_) {
    for (int c = 0; c < nt_; ++c) {
      const double motor = gravity_[c] + out.torque[c];
      if (motor < torque_floor_[c] || motor > torque_ceiling_[c]) out.torque_violation |= 1u << c;
    }
  }
  const double scale = 1.0 + weighted_norm(task_force_) + out.jump_at_fault_norm;
  if (out.status != Status::IterationLimit) {
    out.status = out.final_jump_norm <= options_.jump_tolerance * scale ? Status::Ok : Status::Degraded;
  }
  // set_state keeps every input norm finite; an answer that still overflows is no answer.
  if (!std::isfinite(scale) || !std::isfinite(out.final_jump_norm) || !finite_norm(out.torque) ||
      !finite_norm(out.human_force)) {
    out.status = Status::InvalidInput;
  }
}

}  // namespace ftforce
