// tests/support/cooperation.hpp — random cooperation cases for the strategy property
// tests, and a deliberately plain reference implementation of the paper's strategies
// (dynamic Eigen matrices, JacobiSVD for every pseudo-inverse) to compare the Solver with.
#pragma once

#include "support/random.hpp"

#include "ftforce/kinematics.hpp"
#include "ftforce/solver.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <vector>

namespace ftforce::test {

/// One random case: a chain, a task, a state and a fault (all valid).
struct CooperationCase {
  Chain chain;
  ForceTask task;
  Cooperation state;
  FaultSet faults;
};

struct CooperationOptions {
  int min_joints = 2;
  int max_joints = 7;
  double force_scale = 50.0;    ///< N (and N m); forces drawn in [-scale, scale]
  double torque_scale = 20.0;   ///< N m
  double limit_scale = 30.0;    ///< human limits drawn in [0, scale]
};

/// A random case: standard or modified DH chain, pose, frame, component subset, task-joint
/// subset (>= 2 joints), manipulator force or torque, human force within a random limit
/// (symmetric or not, sometimes zero width), and a fault of 1..nt-1 task joints.
inline CooperationCase random_cooperation(Rng& rng, const CooperationOptions& options = {}) {
  const DhConvention convention = detail::chance(rng, 0.5) ? DhConvention::Standard : DhConvention::Modified;
  DhChainOptions chain_options;
  chain_options.min_joints = options.min_joints;
  chain_options.max_joints = options.max_joints;
  DhChainSample sample = random_dh_chain(rng, convention, chain_options);
  CooperationCase c{sample.chain, ForceTask{}, Cooperation{}, FaultSet{}};
  const int n = c.chain.dof();
  c.task.frame = detail::chance(rng, 0.5) ? Frame::Tool : Frame::Base;
  c.task.components.clear();
  while (c.task.components.empty()) {
    for (int k = 0; k < 6; ++k) {
      if (detail::chance(rng, k < 3 ? 0.8 : 0.4)) c.task.components.push_back(static_cast<Component>(k));
    }
  }
  while (c.task.joints.size() < 2) {
    c.task.joints.clear();
    for (int j = 0; j < n; ++j) {
      if (detail::chance(rng, 0.75)) c.task.joints.push_back(j);
    }
  }
  const int m = static_cast<int>(c.task.components.size());
  const int nt = static_cast<int>(c.task.joints.size());
  c.state.q = random_pose(c.chain, rng);
  if (detail::chance(rng, 0.5)) {
    c.state.manipulator_force.resize(m);
    for (int i = 0; i < m; ++i) c.state.manipulator_force[i] = detail::uniform(rng, -options.force_scale, options.force_scale);
  } else {
    c.state.torque.resize(nt);
    for (int i = 0; i < nt; ++i) c.state.torque[i] = detail::uniform(rng, -options.torque_scale, options.torque_scale);
  }
  c.state.human_force.resize(m);
  c.state.human_min.resize(m);
  c.state.human_max.resize(m);
  for (int i = 0; i < m; ++i) {
    double lo, hi;
    if (detail::chance(rng, 0.1)) {
      lo = hi = 0.0;  // this component: the human cannot help
    } else if (detail::chance(rng, 0.6)) {
      hi = detail::uniform(rng, 0.0, options.limit_scale);
      lo = -hi;
    } else {
      lo = detail::uniform(rng, -options.limit_scale, options.limit_scale);
      hi = lo + detail::uniform(rng, 0.0, options.limit_scale);
    }
    c.state.human_min[i] = lo;
    c.state.human_max[i] = hi;
    c.state.human_force[i] = lo == hi ? lo : detail::uniform(rng, lo, hi);
  }
  const int locked = std::uniform_int_distribution<int>(1, nt - 1)(rng);
  std::vector<int> pool = c.task.joints;
  std::shuffle(pool.begin(), pool.end(), rng);
  for (int k = 0; k < locked; ++k) c.faults.add(pool[static_cast<std::size_t>(k)]);
  return c;
}

/// Plain pseudo-inverse: JacobiSVD, singular values <= max(tolerance * s_max, floor) dropped.
inline Eigen::MatrixXd plain_pinv(const Eigen::MatrixXd& a, double tolerance, int* rank = nullptr,
                                  double floor = 0.0) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(s.size());
  int r = 0;
  const double threshold = std::max(tolerance * (s.size() > 0 ? s[0] : 0.0), floor);
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s[i] > threshold && s[i] > 0) {
      inverse[i] = 1.0 / s[i];
      ++r;
    }
  }
  if (rank) *rank = r;
  return svd.matrixV() * inverse.asDiagonal() * svd.matrixU().transpose();
}

/// What the reference computes, in the same units and order as Result.
struct PlainResult {
  Eigen::MatrixXd p, pk;             // m x nt; pk has the locked columns zeroed
  Eigen::VectorXd tau, force;        // nt, m (F)
  Eigen::VectorXd jump_at_fault, torque, manipulator_force, human_force, final_jump;
  int rank = 0, rank_after = 0;
  /// Conditioning: the smallest singular value (over J_task and Pk) that is not an exact
  /// zero (ratio to the largest above 1e-12). Below ~1e-3 rank decisions and accuracy
  /// depend on rounding, so comparisons between implementations are not meaningful.
  double smallest_kept_ratio = 1.0;
};

/// The paper's strategies written straight from the equations, full-width matrices.
inline PlainResult plain_strategy(const CooperationCase& c, Strategy strategy) {
  PlainResult out;
  const ForceTask task = resolve_task(c.chain, c.task);
  const int m = static_cast<int>(task.components.size());
  const int nt = static_cast<int>(task.joints.size());
  const Eigen::MatrixXd j = jacobian(c.chain, Eigen::VectorXd(c.state.q), task.frame);
  Eigen::MatrixXd jt(m, nt);
  for (int r = 0; r < m; ++r) {
    for (int k = 0; k < nt; ++k) jt(r, k) = j(static_cast<int>(task.components[static_cast<std::size_t>(r)]), task.joints[static_cast<std::size_t>(k)]);
  }
  out.p = plain_pinv(jt.transpose(), task.rank_tolerance, &out.rank);
  out.tau = c.state.manipulator_force.size() > 0 ? Eigen::VectorXd(jt.transpose() * Eigen::VectorXd(c.state.manipulator_force))
                                                 : Eigen::VectorXd(c.state.torque);
  const Eigen::VectorXd hf = c.state.human_force;
  const Eigen::VectorXd lo = c.state.human_min, hi = c.state.human_max;
  out.force = out.p * out.tau + hf;
  out.pk = out.p;
  for (int k = 0; k < nt; ++k) {
    if (c.faults.contains(task.joints[static_cast<std::size_t>(k)])) out.pk.col(k).setZero();
  }
  // Pk's rank ignores what is rounding noise on the scale of P (1e-13 of its largest
  // singular value), as the Solver documents.
  const double p_largest = Eigen::JacobiSVD<Eigen::MatrixXd>(out.p).singularValues()(0);
  const Eigen::MatrixXd pk_pinv = plain_pinv(out.pk, task.rank_tolerance, &out.rank_after, 1e-13 * p_largest);
  {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(out.pk);
    const Eigen::VectorXd s = svd.singularValues();
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      if (s[i] > 1e-12 * p_largest) out.smallest_kept_ratio = std::min(out.smallest_kept_ratio, s[i] / s[0]);
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd_full(jt);
    const Eigen::VectorXd sf = svd_full.singularValues();
    for (Eigen::Index i = 0; i < sf.size(); ++i) {
      const double ratio = sf[0] > 0 ? sf[i] / sf[0] : 0.0;
      if (ratio > 1e-12) out.smallest_kept_ratio = std::min(out.smallest_kept_ratio, ratio);
    }
  }
  out.jump_at_fault = out.pk * out.tau - out.p * out.tau;
  Eigen::VectorXd u, human;
  if (strategy == Strategy::RobotFirst) {
    u = -pk_pinv * out.jump_at_fault;
    const Eigen::VectorXd residual = out.jump_at_fault + out.pk * u;
    human = (hf - residual).cwiseMax(lo).cwiseMin(hi);
  } else {
    human = (hf - out.jump_at_fault).cwiseMax(lo).cwiseMin(hi);
    u = -pk_pinv * (out.jump_at_fault + human - hf);
  }
  out.torque = out.tau + u;  // locked rows of pk_pinv are zero up to rounding
  out.manipulator_force = out.pk * out.torque;
  out.human_force = human;
  out.final_jump = out.manipulator_force + human - out.force;
  return out;
}

}  // namespace ftforce::test
