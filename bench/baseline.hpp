// bench/baseline.hpp — the reference ftforce is benchmarked against: the same outputs,
// computed the way a C++ user would write them from the paper. Orocos KDL for the kinematics
// (a KDL::Chain built from the DH table with KDL::Frame::DH / DH_Craig1989,
// ChainFkSolverPos_recursive + ChainJntToJacSolver, and ChainDynParam for the gravity torque),
// Eigen::MatrixXd / VectorXd everywhere, Eigen::JacobiSVD for every pseudo-inverse, and for
// the optimal strategy the same primal active-set bounded least-squares method as
// ftforce/bvls.hpp, written on dynamic matrices (baseline.cpp).
//
// Same work per call as ftforce::Solver: set_state computes one Jacobian, P and the torques
// per state; solve computes Pk, its pseudo-inverse and the strategy per fault.
#pragma once

#include "cases.hpp"

#include "ftforce/solver.hpp"

#include <Eigen/Dense>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace ftforce::bench {

/// What the baseline computes, in ftforce::Result's units and order (nt task joints,
/// m components).
struct BaselineResult {
  Status status = Status::NoState;
  int rank_after = 0;
  Eigen::VectorXd jump_at_fault;
  Eigen::VectorXd torque;
  Eigen::VectorXd torque_change;
  Eigen::VectorXd manipulator_force;
  Eigen::VectorXd human_force;
  Eigen::VectorXd human_change;
  Eigen::VectorXd final_jump;
  double final_jump_norm = 0.0;
  std::uint32_t torque_violation = 0;
};

class Baseline {
 public:
  explicit Baseline(const Case& c);
  Baseline(const Baseline&) = delete;  // the KDL solvers keep a reference to chain_
  Baseline& operator=(const Baseline&) = delete;

  /// Kinematics, torques, P = pinv(J_task^T) (and G(q) where a torque limit needs it).
  void set_state(const Cooperation& in);
  /// Pk, pinv(Pk) and the strategy, from the last state.
  void solve(const FaultSet& faults, Strategy strategy, BaselineResult& out);

  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] const Eigen::MatrixXd& task_pinv() const { return p_; }

 private:
  void optimal(const Eigen::MatrixXd& pk_healthy, const std::vector<int>& healthy, BaselineResult& out);
  void finish(const std::vector<int>& healthy, BaselineResult& out) const;

  std::unique_ptr<KDL::Chain> chain_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac_;
  std::unique_ptr<KDL::ChainDynParam> dyn_;
  ForceTask task_;
  SolverOptions options_;
  int n_ = 0, m_ = 0, nt_ = 0;
  bool tool_frame_ = true;
  bool motor_bounded_ = false;  // limits on G + tau + U (the model has inertials)
  bool any_limit_ = false;      // some task joint has a finite torque limit
  Eigen::VectorXd torque_min_, torque_max_;

  KDL::JntArray q_, g_;
  KDL::Jacobian jacobian_;
  Eigen::MatrixXd p_;
  int rank_ = 0;
  double p_largest_ = 0.0;
  Eigen::VectorXd tau_, gravity_, human_force_, human_min_, human_max_, task_force_;
};

}  // namespace ftforce::bench
