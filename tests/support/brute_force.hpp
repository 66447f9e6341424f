// tests/support/brute_force.hpp — the bounded least-squares reference of the optimal
// strategy's tests: every assignment of each variable to its lower bound, upper bound or free,
// each solved exactly by its KKT system (small problems only: 3^n assignments).
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <vector>

namespace ftforce::test {

// min ||C x - d||^2 s.t. E x = f over the variables in `free` (others fixed at x0), by the
// KKT system, least squares with a rank-revealing solve. Returns false if infeasible.
inline bool equality_ls(const Eigen::MatrixXd& C, const Eigen::VectorXd& d, const Eigen::MatrixXd& E,
                 const Eigen::VectorXd& f, const std::vector<int>& free, Eigen::VectorXd& x) {
  const int nf = static_cast<int>(free.size());
  const int me = static_cast<int>(E.rows());
  Eigen::VectorXd d_rest = d - C * x;  // x holds the fixed values, free entries zero
  Eigen::VectorXd f_rest = f - E * x;
  Eigen::MatrixXd cf(C.rows(), nf), ef(me, nf);
  for (int k = 0; k < nf; ++k) {
    cf.col(k) = C.col(free[static_cast<std::size_t>(k)]);
    ef.col(k) = E.col(free[static_cast<std::size_t>(k)]);
  }
  if (nf + me == 0) return true;  // nothing free, nothing to satisfy
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nf + me, nf + me);
  kkt.topLeftCorner(nf, nf) = cf.transpose() * cf;
  kkt.topRightCorner(nf, me) = ef.transpose();
  kkt.bottomLeftCorner(me, nf) = ef;
  Eigen::VectorXd rhs(nf + me);
  rhs << cf.transpose() * d_rest, f_rest;
  const Eigen::VectorXd sol = kkt.completeOrthogonalDecomposition().solve(rhs);
  if ((kkt * sol - rhs).norm() > 1e-8 * (1.0 + rhs.norm())) return false;
  for (int k = 0; k < nf; ++k) x[free[static_cast<std::size_t>(k)]] = sol[k];
  return true;
}

// The smallest objective over every assignment of each variable to lower / upper / free.
inline double brute_force(const Eigen::MatrixXd& C, const Eigen::VectorXd& d, const Eigen::MatrixXd& E,
                   const Eigen::VectorXd& f, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(lo.size());
  int combos = 1;
  for (int j = 0; j < n; ++j) combos *= 3;
  double best = std::numeric_limits<double>::infinity();
  for (int code = 0; code < combos; ++code) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> free;
    int rest = code;
    bool ok = true;
    for (int j = 0; j < n; ++j, rest /= 3) {
      const int role = rest % 3;
      if (lo[j] == hi[j]) {
        x[j] = lo[j];
        if (role != 0) ok = false;  // count the fixed variable once
      } else if (role == 1) {
        if (!std::isfinite(lo[j])) ok = false;
        x[j] = lo[j];
      } else if (role == 2) {
        if (!std::isfinite(hi[j])) ok = false;
        x[j] = hi[j];
      } else {
        free.push_back(j);
      }
    }
    if (!ok || !equality_ls(C, d, E, f, free, x)) continue;
    bool feasible = true;
    for (int j = 0; j < n; ++j) feasible = feasible && x[j] >= lo[j] - 1e-9 * (1 + std::abs(lo[j])) && x[j] <= hi[j] + 1e-9 * (1 + std::abs(hi[j]));
    if (!feasible) continue;
    best = std::min(best, (C * x - d).squaredNorm());
  }
  return best;
}

}  // namespace ftforce::test
