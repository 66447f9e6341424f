// bench/baseline.cpp — see baseline.hpp. Written as a user would write it from the paper and
// the project's documentation: dynamic Eigen types, temporaries where they are natural, KDL
// for the kinematics, JacobiSVD for every pseudo-inverse. It is not tuned, and it is not
// slowed down either: KDL solvers and joint arrays are built once, as any user would.
#include "baseline.hpp"

#include "ftforce/bvls.hpp"  // the Bound enum and the tolerances of the same method

#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ftforce::bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double bound_tolerance(double bound) { return 1e-9 * (1.0 + (std::isfinite(bound) ? std::abs(bound) : 0.0)); }

// Pseudo-inverse by JacobiSVD: singular values <= max(tolerance * s_max, floor) dropped.
Eigen::MatrixXd pinv(const Eigen::MatrixXd& a, double tolerance, double floor, int& rank, double* largest = nullptr,
                     double* smallest_kept = nullptr) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double threshold = std::max(tolerance * (s.size() > 0 ? s[0] : 0.0), floor);
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(s.size());
  rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s[i] > threshold && s[i] > 0.0) {
      inverse[i] = 1.0 / s[i];
      ++rank;
    }
  }
  if (largest) *largest = s.size() > 0 ? s[0] : 0.0;
  if (smallest_kept) *smallest_kept = rank > 0 ? s[rank - 1] : 0.0;
  return svd.matrixV() * inverse.asDiagonal() * svd.matrixU().transpose();
}

// ---- the bounded least-squares method of ftforce/bvls.hpp, on dynamic matrices -------------
// minimise 1/2 ||C x - d||^2 subject to E x = f, lo <= x <= hi: primal active set on the
// bounds from a feasible start, equalities through a null-space basis of E on the free
// variables, minimum-norm subproblem solves, the same rank and sign tolerances and the same
// anti-cycling rule. (Input validation is left out: the callers below build valid problems.)
namespace dyn {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using bvls::Bound;

struct Problem {
  MatrixXd C;
  VectorXd d;
  MatrixXd E;  // 0 rows: no equalities
  VectorXd f;
  VectorXd lo, hi;
};

struct Result {
  bool capped = false;
  int iterations = 0;
  VectorXd x;
  std::vector<Bound> active;
  VectorXd multipliers;
};

class ActiveSet {
 public:
  explicit ActiveSet(const Problem& pb) : pb_(pb) {}

  Result run(const VectorXd& x0, const std::vector<Bound>* warm) {
    n_ = static_cast<int>(pb_.C.cols());
    m_ = static_cast<int>(pb_.C.rows());
    me_ = static_cast<int>(pb_.E.rows());
    c_norm_ = pb_.C.norm();
    d_norm_ = pb_.d.norm();
    es_ = MatrixXd(me_, n_);
    for (int i = 0; i < me_; ++i) {
      const double s = pb_.E.row(i).norm();
      es_.row(i) = pb_.E.row(i) / (s > 0.0 ? s : 1.0);
    }
    init(x0, warm);
    if (me_ > 0) make_independent();

    Result res;
    const int cap = bvls::default_max_iterations(n_, me_);
    int degenerate_run = 0, last_released = -1;
    for (int it = 0; it < cap; ++it) {
      res.iterations = it + 1;
      const bool bland = degenerate_run >= bvls::kBlandAfter;
      r_ = pb_.C * x_ - pb_.d;
      bool moved = false;
      if (direction()) {
        int block = -1;
        const double alpha = ratio_test(bland, block);
        moved = alpha > 0.0;
        for (int j : free_) x_[j] = std::clamp(x_[j] + alpha * p_[j], pb_.lo[j], pb_.hi[j]);
        if (block >= 0) {
          const bool lower = p_[block] < 0.0;
          x_[block] = lower ? pb_.lo[block] : pb_.hi[block];
          state_[static_cast<std::size_t>(block)] = lower ? Bound::Lower : Bound::Upper;
        }
        if (moved) {
          degenerate_run = 0;
          std::fill(no_release_.begin(), no_release_.end(), false);
        } else {
          ++degenerate_run;
          if (block >= 0 && block == last_released) no_release_[static_cast<std::size_t>(block)] = true;
        }
        last_released = -1;
        if (block >= 0) continue;
        r_ = pb_.C * x_ - pb_.d;
      }
      multipliers();
      const int release = choose_release(bland);
      if (release < 0) return finish(res, false);
      state_[static_cast<std::size_t>(release)] = Bound::Free;
      last_released = release;
      if (!moved) ++degenerate_run;
    }
    r_ = pb_.C * x_ - pb_.d;
    gather_free();
    factor_equalities();
    multipliers();
    return finish(res, true);
  }

 private:
  double x_scale(const VectorXd& x) const {
    const double xs = x.size() > 0 ? x.lpNorm<Eigen::Infinity>() : 0.0;
    return c_norm_ > 0.0 ? std::max(xs, d_norm_ / c_norm_) : xs;
  }

  void init(const VectorXd& x0, const std::vector<Bound>* warm) {
    x_ = x0;
    const double tol = bvls::kFeasibilityTol * x_scale(x0);
    state_.assign(static_cast<std::size_t>(n_), Bound::Free);
    no_release_.assign(static_cast<std::size_t>(n_), false);
    for (int j = 0; j < n_; ++j) {
      const double l = pb_.lo[j], h = pb_.hi[j];
      x_[j] = std::clamp(x_[j], l, h);
      if (l == h) {
        state_[static_cast<std::size_t>(j)] = Bound::Fixed;
        x_[j] = l;
        continue;
      }
      const bool at_lo = std::isfinite(l) && x_[j] - l <= tol;
      const bool at_hi = std::isfinite(h) && h - x_[j] <= tol;
      Bound want = warm ? (*warm)[static_cast<std::size_t>(j)] : (at_lo ? Bound::Lower : at_hi ? Bound::Upper : Bound::Free);
      if (want == Bound::Lower && at_lo) {
        state_[static_cast<std::size_t>(j)] = Bound::Lower;
        x_[j] = l;
      } else if (want == Bound::Upper && at_hi) {
        state_[static_cast<std::size_t>(j)] = Bound::Upper;
        x_[j] = h;
      }
    }
  }

  static int leading_rank(const MatrixXd& qr, double tol) {
    const int k = static_cast<int>(std::min(qr.rows(), qr.cols()));
    int r = 0;
    while (r < k && std::abs(qr(r, r)) > tol) ++r;
    return r;
  }

  int eq_rank_where(bool include_held) {
    std::vector<int> cols;
    for (int j = 0; j < n_; ++j) {
      const Bound b = state_[static_cast<std::size_t>(j)];
      if (b == Bound::Free || (include_held && b != Bound::Fixed)) cols.push_back(j);
    }
    if (cols.empty()) return 0;
    MatrixXd eft(cols.size(), me_);
    for (std::size_t k = 0; k < cols.size(); ++k) eft.row(static_cast<Eigen::Index>(k)) = es_.col(cols[k]).transpose();
    Eigen::ColPivHouseholderQR<MatrixXd> qr(eft);
    return leading_rank(qr.matrixQR(), bvls::kRankTol);
  }

  void make_independent() {
    const int target = eq_rank_where(true);
    int current = eq_rank_where(false);
    for (int j = 0; j < n_ && current < target; ++j) {
      const Bound held = state_[static_cast<std::size_t>(j)];
      if (held != Bound::Lower && held != Bound::Upper) continue;
      state_[static_cast<std::size_t>(j)] = Bound::Free;
      const int trial = eq_rank_where(false);
      if (trial > current) {
        current = trial;
      } else {
        state_[static_cast<std::size_t>(j)] = held;
      }
    }
  }

  void gather_free() {
    free_.clear();
    for (int j = 0; j < n_; ++j) {
      if (state_[static_cast<std::size_t>(j)] == Bound::Free) free_.push_back(j);
    }
  }

  void factor_equalities() {
    eq_rank_ = 0;
    const int nf = static_cast<int>(free_.size());
    if (me_ == 0 || nf == 0) return;
    MatrixXd eft(nf, me_);
    for (int k = 0; k < nf; ++k) eft.row(k) = es_.col(free_[static_cast<std::size_t>(k)]).transpose();
    eq_qr_.compute(eft);
    eq_rank_ = leading_rank(eq_qr_.matrixQR(), bvls::kRankTol);
    q_ = eq_qr_.householderQ();
  }

  bool direction() {
    gather_free();
    factor_equalities();
    p_ = VectorXd::Zero(n_);
    const int nf = static_cast<int>(free_.size());
    if (nf == 0) return false;
    const int nz = nf - eq_rank_;
    if (nz == 0) return false;
    MatrixXd cf(m_, nf);
    for (int k = 0; k < nf; ++k) cf.col(k) = pb_.C.col(free_[static_cast<std::size_t>(k)]);
    const MatrixXd a = me_ > 0 ? MatrixXd(cf * q_.rightCols(nz)) : cf;
    const VectorXd y = min_norm(a, -r_);
    const VectorXd v = me_ > 0 ? VectorXd(q_.rightCols(nz) * y) : y;
    for (int k = 0; k < nf; ++k) p_[free_[static_cast<std::size_t>(k)]] = v[k];
    return p_.lpNorm<Eigen::Infinity>() > bvls::kStepTol * x_scale(x_);
  }

  // Minimum-norm least squares with the rank decided by |R_kk| > kRankTol * ||C||_F.
  VectorXd min_norm(const MatrixXd& a, VectorXd rhs) const {
    const int k = static_cast<int>(a.cols());
    VectorXd y = VectorXd::Zero(k);
    if (m_ == 0 || k == 0) return y;
    const double tol = bvls::kRankTol * c_norm_;
    if (!(a.colwise().norm().maxCoeff() > tol)) return y;
    Eigen::ColPivHouseholderQR<MatrixXd> qr(a);
    const int r = leading_rank(qr.matrixQR(), tol);
    if (r == 0) return y;
    rhs.applyOnTheLeft(qr.householderQ().adjoint());
    VectorXd z = rhs.head(r);
    VectorXd w = VectorXd::Zero(k);
    if (r == k) {
      qr.matrixQR().topLeftCorner(r, r).triangularView<Eigen::Upper>().solveInPlace(z);
      w.head(r) = z;
    } else {
      const MatrixXd mt = qr.matrixQR().topRows(r).triangularView<Eigen::Upper>().transpose();
      Eigen::HouseholderQR<MatrixXd> mn(mt);
      mn.matrixQR().topLeftCorner(r, r).triangularView<Eigen::Upper>().transpose().solveInPlace(z);
      w.head(r) = z;
      w.applyOnTheLeft(mn.householderQ());
    }
    return qr.colsPermutation() * w;
  }

  double ratio_test(bool bland, int& block) const {
    const double ignore = bvls::kDirectionTol * p_.lpNorm<Eigen::Infinity>();
    double alpha = 1.0, block_p = 0.0;
    block = -1;
    for (int j : free_) {
      const double pj = p_[j];
      if (std::abs(pj) <= ignore) continue;
      double t;
      if (pj < 0.0 && std::isfinite(pb_.lo[j])) {
        t = (pb_.lo[j] - x_[j]) / pj;
      } else if (pj > 0.0 && std::isfinite(pb_.hi[j])) {
        t = (pb_.hi[j] - x_[j]) / pj;
      } else {
        continue;
      }
      t = std::max(t, 0.0);
      const bool better = block < 0 ? t < alpha : (t < alpha || (t == alpha && !bland && std::abs(pj) > block_p));
      if (better) {
        alpha = t;
        block = j;
        block_p = std::abs(pj);
      }
    }
    return alpha;
  }

  void multipliers() {
    const VectorXd g = pb_.C.transpose() * r_;
    VectorXd lam = VectorXd::Zero(me_);
    const int nf = static_cast<int>(free_.size());
    if (me_ > 0 && nf > 0 && eq_rank_ > 0) {
      VectorXd gf(nf);
      for (int k = 0; k < nf; ++k) gf[k] = g[free_[static_cast<std::size_t>(k)]];
      const VectorXd w = q_.transpose() * gf;
      VectorXd z = w.head(eq_rank_);
      eq_qr_.matrixQR().topLeftCorner(eq_rank_, eq_rank_).triangularView<Eigen::Upper>().solveInPlace(z);
      VectorXd full = VectorXd::Zero(me_);
      full.head(eq_rank_) = z;
      lam = eq_qr_.colsPermutation() * full;
    }
    mu_ = me_ > 0 ? VectorXd(g - es_.transpose() * lam) : g;
  }

  int choose_release(bool bland) const {
    const double tol = bvls::kMultiplierTol * c_norm_ * (c_norm_ * (n_ > 0 ? x_.norm() : 0.0) + d_norm_);
    int best = -1;
    double best_v = tol;
    for (int j = 0; j < n_; ++j) {
      if (no_release_[static_cast<std::size_t>(j)]) continue;
      const Bound b = state_[static_cast<std::size_t>(j)];
      const double v = b == Bound::Lower ? -mu_[j] : b == Bound::Upper ? mu_[j] : -kInf;
      if (!(v > tol)) continue;
      if (bland) return j;
      if (v > best_v) {
        best_v = v;
        best = j;
      }
    }
    return best;
  }

  Result finish(Result& res, bool capped) const {
    res.capped = capped;
    res.x = x_;
    res.active = state_;
    res.multipliers = VectorXd::Zero(n_);
    for (int j = 0; j < n_; ++j) {
      if (state_[static_cast<std::size_t>(j)] != Bound::Free) res.multipliers[j] = mu_[j];
    }
    return res;
  }

  const Problem& pb_;
  int n_ = 0, m_ = 0, me_ = 0, eq_rank_ = 0;
  double c_norm_ = 0.0, d_norm_ = 0.0;
  MatrixXd es_, q_;
  VectorXd x_, p_, r_, mu_;
  std::vector<Bound> state_;
  std::vector<bool> no_release_;
  std::vector<int> free_;
  Eigen::ColPivHouseholderQR<MatrixXd> eq_qr_;
};

Result solve(const Problem& pb, const VectorXd& x0) { return ActiveSet(pb).run(x0, nullptr); }

}  // namespace dyn

// KDL frame of an Eigen isometry.
KDL::Frame to_kdl(const Transform& t) {
  const Eigen::Matrix3d& r = t.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

KDL::RigidBodyInertia to_kdl(const std::optional<Inertial>& in) {
  if (!in) return KDL::RigidBodyInertia::Zero();
  const Eigen::Matrix3d& i = in->inertia;
  return KDL::RigidBodyInertia(in->mass, KDL::Vector(in->com.x(), in->com.y(), in->com.z()),
                               KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
}

}  // namespace

Baseline::Baseline(const Case& c)
    : task_(resolve_task(c.chain, c.task)), options_(c.options) {
  n_ = c.chain.dof();
  m_ = static_cast<int>(task_.components.size());
  nt_ = static_cast<int>(task_.joints.size());
  tool_frame_ = task_.frame == Frame::Tool;
  // The KDL chain from the DH table (as tests/test_kdl.cpp builds it), with the link
  // inertials of the model on the joint segments (KDL wants them in the segment's tip frame,
  // the DH link frame, which is where the model states them).
  chain_ = std::make_unique<KDL::Chain>();
  for (std::size_t i = 0; i < c.dh.rows.size(); ++i) {
    const DhRow& row = c.dh.rows[i];
    const KDL::RigidBodyInertia inertia = to_kdl(c.chain.joint(static_cast<int>(i)).inertial);
    const KDL::Joint joint(KDL::Joint::RotZ);
    if (c.dh.convention == DhConvention::Standard) {
      chain_->addSegment(KDL::Segment(joint, KDL::Frame::DH(row.a, row.alpha, row.d, row.offset), inertia));
    } else {
      chain_->addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame::DH_Craig1989(row.a, row.alpha, 0.0, 0.0)));
      chain_->addSegment(KDL::Segment(joint, KDL::Frame::DH_Craig1989(0.0, 0.0, row.d, row.offset), inertia));
    }
  }
  chain_->addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(c.dh.tool)));
  fk_ = std::make_unique<KDL::ChainFkSolverPos_recursive>(*chain_);
  jac_ = std::make_unique<KDL::ChainJntToJacSolver>(*chain_);
  const Eigen::Vector3d& g = c.chain.gravity();
  dyn_ = std::make_unique<KDL::ChainDynParam>(*chain_, KDL::Vector(g.x(), g.y(), g.z()));
  q_ = KDL::JntArray(static_cast<unsigned>(n_));
  g_ = KDL::JntArray(static_cast<unsigned>(n_));
  jacobian_ = KDL::Jacobian(static_cast<unsigned>(n_));

  // Torque limits as the Solver takes them: the options' or the model's.
  torque_min_ = Eigen::VectorXd::Constant(nt_, -kInf);
  torque_max_ = Eigen::VectorXd::Constant(nt_, kInf);
  if (!options_.no_torque_limits) {
    for (int k = 0; k < nt_; ++k) {
      if (options_.torque_min.size() > 0) {
        torque_min_[k] = options_.torque_min[k];
        torque_max_[k] = options_.torque_max[k];
      } else {
        torque_min_[k] = c.chain.joint(task_.joints[static_cast<std::size_t>(k)]).torque_min;
        torque_max_[k] = c.chain.joint(task_.joints[static_cast<std::size_t>(k)]).torque_max;
      }
      any_limit_ = any_limit_ || std::isfinite(torque_min_[k]) || std::isfinite(torque_max_[k]);
    }
  }
  motor_bounded_ = options_.gravity && c.chain.has_inertials();
}

void Baseline::set_state(const Cooperation& in) {
  q_.data = in.q;
  jac_->JntToJac(q_, jacobian_);
  if (tool_frame_) {
    KDL::Frame tool;
    fk_->JntToCart(q_, tool);
    jacobian_.changeBase(tool.M.Inverse());
  }
  Eigen::MatrixXd j_task(m_, nt_);
  for (int r = 0; r < m_; ++r) {
    for (int k = 0; k < nt_; ++k) {
      j_task(r, k) = jacobian_.data(static_cast<int>(task_.components[static_cast<std::size_t>(r)]),
                                    task_.joints[static_cast<std::size_t>(k)]);
    }
  }
  // Eq. (18): P = pinv(J_task^T).
  double smallest_kept = 0.0;
  p_ = pinv(j_task.transpose(), task_.rank_tolerance, 0.0, rank_, nullptr, &smallest_kept);
  p_largest_ = rank_ > 0 ? 1.0 / smallest_kept : 0.0;
  tau_ = in.manipulator_force.size() > 0 ? Eigen::VectorXd(j_task.transpose() * Eigen::VectorXd(in.manipulator_force))
                                         : Eigen::VectorXd(in.torque);
  human_force_ = in.human_force;
  human_min_ = in.human_min;
  human_max_ = in.human_max;
  task_force_ = p_ * tau_ + human_force_;
  gravity_ = Eigen::VectorXd::Zero(nt_);
  if (motor_bounded_ && any_limit_) {  // G(q) matters only against a finite limit
    dyn_->JntToGravity(q_, g_);
    for (int k = 0; k < nt_; ++k) gravity_[k] = g_(static_cast<unsigned>(task_.joints[static_cast<std::size_t>(k)]));
  }
}

void Baseline::solve(const FaultSet& faults, Strategy strategy, BaselineResult& out) {
  // Eq. (9)/(13): the locked joints' columns of P replaced by zero.
  Eigen::MatrixXd pk = p_;
  std::vector<int> healthy;
  for (int k = 0; k < nt_; ++k) {
    if (faults.contains(task_.joints[static_cast<std::size_t>(k)])) {
      pk.col(k).setZero();
    } else {
      healthy.push_back(k);
    }
  }
  const Eigen::MatrixXd pk_pinv = pinv(pk, task_.rank_tolerance, 1e-13 * p_largest_, out.rank_after);
  out.jump_at_fault = pk * tau_ - p_ * tau_;  // dF0 = -P_k tau_k
  out.torque_violation = 0;
  if (strategy == Strategy::Optimal) {
    Eigen::MatrixXd pkh(m_, static_cast<Eigen::Index>(healthy.size()));
    for (std::size_t k = 0; k < healthy.size(); ++k) pkh.col(static_cast<Eigen::Index>(k)) = p_.col(healthy[k]);
    optimal(pkh, healthy, out);
    return;
  }
  Eigen::VectorXd u, human;
  if (strategy == Strategy::RobotFirst) {  // Eqs. (34)-(36), the sign of (36) corrected
    u = -pk_pinv * out.jump_at_fault;
    const Eigen::VectorXd residual = out.jump_at_fault + pk * u;
    human = (human_force_ - residual).cwiseMax(human_min_).cwiseMin(human_max_);
  } else {  // Eqs. (38)-(42) as NOTES.md reads them
    human = (human_force_ - out.jump_at_fault).cwiseMax(human_min_).cwiseMin(human_max_);
    u = -pk_pinv * (out.jump_at_fault + human - human_force_);
  }
  out.torque_change = Eigen::VectorXd::Zero(nt_);
  for (int k : healthy) out.torque_change[k] = u[k];
  out.human_force = human;
  out.status = Status::Ok;
  finish(healthy, out);
  // The paper's strategies ignore the torque limits: beyond a healthy motor's, the status says
  // so whatever the jump (docs/scenario-format.md, the status table).
  for (int k : healthy) {
    if ((out.torque_violation >> k) & 1u) out.status = Status::OverTorqueLimit;
  }
}

void Baseline::optimal(const Eigen::MatrixXd& pkh, const std::vector<int>& healthy, BaselineResult& out) {
  const int h = static_cast<int>(healthy.size());
  for (int k = 0; k < nt_; ++k) {
    const double motor = gravity_[k] + tau_[k];
    if (motor < torque_min_[k] - bound_tolerance(torque_min_[k]) || motor > torque_max_[k] + bound_tolerance(torque_max_[k])) {
      out.torque_violation |= 1u << k;
    }
  }
  if (out.torque_violation != 0) {
    out.status = Status::InfeasibleBeforeFault;
    return;
  }
  // Eq. (32) under the limits, x = [U; dh], variables scaled to unit columns; then the
  // lexicographic tie-break stages, as the Solver documents them.
  const int nv = h + m_;
  // A joint whose column is rounding noise of P (norm <= 1e-13 s_max(P)) keeps its torque.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(nv);
  Eigen::MatrixXd pks = Eigen::MatrixXd::Zero(m_, h);
  std::vector<bool> powerless(static_cast<std::size_t>(h), false);
  for (int k = 0; k < h; ++k) {
    const double norm = pkh.col(k).norm();
    if (norm > 1e-13 * p_largest_) {
      scale[k] = 1.0 / norm;
      pks.col(k) = pkh.col(k) * scale[k];
    } else {
      powerless[static_cast<std::size_t>(k)] = true;
    }
  }
  dyn::Problem pb;
  pb.C = Eigen::MatrixXd::Zero(m_, nv);
  pb.C.leftCols(h) = pks;
  pb.C.rightCols(m_).setIdentity();
  pb.d = -out.jump_at_fault;
  pb.E = Eigen::MatrixXd(0, nv);
  pb.f = Eigen::VectorXd(0);
  pb.lo = Eigen::VectorXd(nv);
  pb.hi = Eigen::VectorXd(nv);
  for (int k = 0; k < h; ++k) {
    const int c = healthy[static_cast<std::size_t>(k)];
    const double motor = gravity_[c] + tau_[c];
    pb.lo[k] = std::min(torque_min_[c] - motor, 0.0) / scale[k];
    pb.hi[k] = std::max(torque_max_[c] - motor, 0.0) / scale[k];
    if (powerless[static_cast<std::size_t>(k)]) pb.lo[k] = pb.hi[k] = 0.0;
  }
  for (int i = 0; i < m_; ++i) {
    pb.lo[h + i] = std::min(human_min_[i] - human_force_[i], 0.0);
    pb.hi[h + i] = std::max(human_max_[i] - human_force_[i], 0.0);
  }
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(nv).cwiseMax(pb.lo).cwiseMin(pb.hi);
  dyn::Result stage = dyn::solve(pb, start);
  bool capped = stage.capped;
  // Stages 2 and 3: the stage-1 optimum becomes an equality; bounds held with a nonzero
  // multiplier are fixed; then the human's (prefer robot) or the torques' change is
  // minimised, and then the other with the first fixed.
  pb.E = pb.C;
  pb.f = pb.C * stage.x;
  const double multiplier_tol = 1e-9 * (1.0 + pb.d.norm() + pb.C.norm() * stage.x.norm());
  for (int j = 0; j < nv; ++j) {
    const bvls::Bound held = stage.active[static_cast<std::size_t>(j)];
    if ((held == bvls::Bound::Lower || held == bvls::Bound::Upper) && std::abs(stage.multipliers[j]) > multiplier_tol) {
      pb.lo[j] = pb.hi[j] = stage.x[j];
    }
  }
  const bool human_first_stage = options_.prefer == Prefer::Robot;
  for (int s = 0; s < 2; ++s) {
    const bool minimise_human = (s == 0) == human_first_stage;
    const int begin = minimise_human ? h : 0;
    const int size = minimise_human ? m_ : h;
    if (size == 0) continue;
    const Eigen::VectorXd x_stage = stage.x;
    if (s == 1) {
      const int fixed_begin = minimise_human ? 0 : h;
      const int fixed_size = minimise_human ? h : m_;
      for (int j = fixed_begin; j < fixed_begin + fixed_size; ++j) pb.lo[j] = pb.hi[j] = x_stage[j];
    }
    pb.C = Eigen::MatrixXd::Zero(size, nv);
    for (int j = 0; j < size; ++j) pb.C(j, begin + j) = scale[begin + j];
    pb.d = Eigen::VectorXd::Zero(size);
    stage = dyn::ActiveSet(pb).run(x_stage, &stage.active);
    capped = capped || stage.capped;
  }
  const Eigen::VectorXd x = stage.x.cwiseProduct(scale);
  out.torque_change = Eigen::VectorXd::Zero(nt_);
  for (int k = 0; k < h; ++k) out.torque_change[healthy[static_cast<std::size_t>(k)]] = x[k];
  out.human_force = human_force_ + x.tail(m_);
  out.status = capped ? Status::IterationLimit : Status::Ok;
  finish(healthy, out);
}

void Baseline::finish(const std::vector<int>& healthy, BaselineResult& out) const {
  out.torque = tau_ + out.torque_change;
  out.human_change = out.human_force - human_force_;
  out.manipulator_force = Eigen::VectorXd::Zero(m_);
  for (int k : healthy) out.manipulator_force += p_.col(k) * out.torque[k];
  out.final_jump = out.manipulator_force + out.human_force - task_force_;
  out.final_jump_norm = out.final_jump.norm();
  out.torque_violation = 0;
  for (int k = 0; k < nt_; ++k) {
    const double motor = gravity_[k] + out.torque[k];
    if (motor < torque_min_[k] - bound_tolerance(torque_min_[k]) || motor > torque_max_[k] + bound_tolerance(torque_max_[k])) {
      out.torque_violation |= 1u << k;
    }
  }
  const double tolerance = options_.jump_tolerance * (1.0 + task_force_.norm() + out.jump_at_fault.norm());
  if (out.status != Status::IterationLimit) out.status = out.final_jump_norm <= tolerance ? Status::Ok : Status::Degraded;
}

}  // namespace ftforce::bench
