// ftforce/ik.hpp — inverse kinematics on the project's own kinematics, for any Chain (DH or
// URDF, with a Tool): the joint values at which the tool frame (the TCP) reaches a pose, or
// only a position, within the joint limits.
// Room: ik. Reads chain, kinematics and fault (the held joints); nothing downstream.
// Construction may allocate and throw std::invalid_argument; solve() is noexcept, never
// allocates and answers through IkStatus, as Solver::solve does.
//
// The method (src/ik.cpp): damped least squares (Levenberg-Marquardt) on the pose error with
// the joint limits as bounds, started from the seed, then from seeded random joint vectors
// within the limits until an attempt reaches the target or the budget (time or attempts) is
// spent. TRAC-IK's idea of restarts within a time budget, without its second thread: the
// attempts are one seeded sequence, so the answers are reproducible (see IkOptions).
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/fault.hpp"
#include "ftforce/kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <span>

namespace ftforce {

/// What the tool frame must match.
enum class IkMode {
  Pose,      ///< position and orientation (6 equations)
  Position,  ///< the TCP's position only (3 equations); the orientation is free
};
const char* to_string(IkMode mode) noexcept;

/// Outcome of IkSolver::solve. 0: reached; > 0 an answer that did not reach; < 0 no answer.
enum class IkStatus : int {
  Ok = 0,            ///< the TCP is within both tolerances of the target, measured at the returned q
  NotReached = 1,    ///< no attempt reached the target within the budget; q is the best found
  InvalidInput = -1, ///< a target or seed that is not finite, a rotation that is not one,
                     ///< a seed of the wrong size, held joints outside the chain or their limits
};
/// "ok", "not_reached", "invalid_input".
const char* to_string(IkStatus status) noexcept;

/// Which clock IkOptions::time_budget is measured on.
enum class IkClock {
  Wall,  ///< elapsed time (std::chrono::steady_clock): what a controller's deadline means
  Cpu,   ///< the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID, read every 16th iteration):
         ///< on a machine shared with other work, the budget an idle machine would give
};

/// Settings fixed for an IkSolver's life (checked by its constructor).
///
/// Determinism: the attempts of one solve are a fixed sequence, a function of the chain,
/// the options (seed included), the target, the seed q and the held joints alone: the first
/// attempt starts at the seed q, attempt k > 1 at the k-th joint vector of a random stream
/// (splitmix64, seeded by `seed`, the same stream for every solve). The answer is the first
/// attempt that reaches the target, else the best one. So with time_budget = 0 (attempts
/// only) a solve is reproducible bit for bit. With a time budget, a solve makes a prefix of
/// that same sequence and the clock decides only how long the prefix is: an `ok` answer is
/// the one the unbounded solve gives (bit for bit); whether it is found in time, and which
/// best answer a not_reached reports, depend on the machine's speed.
struct IkOptions {
  IkMode mode = IkMode::Pose;
  double position_tolerance = 1e-9;     ///< m, |p* - p(q)|; > 0
  double orientation_tolerance = 1e-9;  ///< rad, the angle of R*^T R(q) (Pose mode); > 0
  /// Wall time per solve, s (steady clock, checked every iteration); 0: no time limit, then
  /// max_attempts must be > 0. The default is the field's protocol (TRAC-IK's README).
  double time_budget = 0.005;
  IkClock clock = IkClock::Wall;  ///< what time_budget measures
  /// Attempts per solve (the seeded one and the restarts); 0: as many as the time allows.
  int max_attempts = 0;
  /// Iterations (forward-kinematics evaluations) per attempt before it restarts; > 0.
  int max_iterations = 100;
  /// Seed of the random restarts.
  std::uint64_t seed = 1;
};

/// Everything one solve reports.
struct IkResult {
  IkStatus status = IkStatus::InvalidInput;
  /// The answer (chain.dof() values, rad or m), always within the joint limits: a q that
  /// reaches the target when status is Ok, else the best q found (least error).
  JointVector q;
  /// |p* - p(q)|, m, by forward kinematics at q.
  double position_error = std::numeric_limits<double>::infinity();
  /// Angle of R*^T R(q), rad, by forward kinematics at q; NaN in Position mode.
  double orientation_error = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;         ///< forward-kinematics evaluations, all attempts
  int attempts = 0;           ///< 1 + the restarts made
  bool budget_spent = false;  ///< stopped by the time budget or max_attempts, not by reaching
  /// The target lies beyond the chain's reach (a bound on the distance from the first joint,
  /// computed at set-up): one attempt from the seed is made and the solve stops there.
  bool beyond_reach = false;
};

/// The joint vectors a fault-tolerant configuration search starts from: solve_distinct
/// collects the different answers of one target (a 6-joint arm's branches, points of a
/// redundant arm's self-motion) and `held` fixes joints at their seed values (a locked joint,
/// or one coordinate of a self-motion). One IkSolver per thread.
class IkSolver {
 public:
  /// Copies the chain; validates the options (std::invalid_argument naming the field).
  explicit IkSolver(Chain chain, const IkOptions& options = {});

  /// Solves from the middle of the joint ranges (middle()).
  IkStatus solve(const Transform& target, IkResult& out) noexcept;
  /// Solves from `seed` (dof values; clamped into the limits as a starting point).
  IkStatus solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, IkResult& out) noexcept;
  /// As above, with the joints in `held` (0-based) kept at their seed values, which must lie
  /// within their limits.
  IkStatus solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, const FaultSet& held,
                 IkResult& out) noexcept;
  /// Keeps restarting after the first answer and fills `out` with up to out.size() answers
  /// that reach the target, each farther than `min_distance` (max-norm over the joints, rad
  /// or m) from those before it, in the order found (the seed's attempt first). Spends the
  /// whole budget unless `out` fills up. Returns how many it found (0 when none reached, or
  /// -1 on invalid input); each entry's attempts/iterations count from the solve's start.
  int solve_distinct(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, const FaultSet& held,
                     std::span<IkResult> out, double min_distance = 1e-3) noexcept;

  [[nodiscard]] const Chain& chain() const noexcept { return chain_; }
  [[nodiscard]] const IkOptions& options() const noexcept { return options_; }
  /// The default seed: (q_min + q_max) / 2 where both limits are finite, else the nearest
  /// value to 0 within the limits.
  [[nodiscard]] const JointVector& middle() const noexcept { return middle_; }
  /// Upper bound on the distance of the TCP from the first joint's origin (m), over every q.
  [[nodiscard]] double reach() const noexcept { return reach_; }

 private:
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
  using Error = Eigen::Matrix<double, 6, 1>;

  // One attempt of damped least squares from q_; true when it reached the target.
  bool attempt() noexcept;
  // e_ (the error rows of the mode), squared norm, and the two error measures, at q.
  double evaluate(const JointVector& q, Error& e, double& position_error, double& orientation_error) noexcept;
  bool reached(double position_error, double orientation_error) const noexcept;
  bool out_of_time() noexcept;
  void restart_point() noexcept;  // q_ from the random stream
  double uniform() noexcept;      // [0, 1) from the stream
  // Checks the inputs and prepares one solve (the stream, the deadline, the held joints).
  bool begin(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, const FaultSet& held) noexcept;
  // Runs attempts until one reaches (then true) or the budget is spent; the best in best_*.
  bool run_attempts() noexcept;
  void report(IkStatus status, IkResult& out) const noexcept;

  Chain chain_;
  IkOptions options_;
  int n_ = 0;
  int rows_ = 6;
  JointVector lo_, hi_, middle_;
  JointVector sample_lo_, sample_hi_;  // where restarts are drawn: the limits, or +-pi where infinite
  Eigen::Vector3d reach_centre_ = Eigen::Vector3d::Zero();
  double reach_ = 0.0;

  // One solve.
  Transform target_ = Transform::Identity();
  JointVector seed_;
  std::uint32_t held_ = 0;           // bit i: joint i held at its seed value
  std::uint64_t stream_ = 0;
  bool timed_ = false;
  std::int64_t deadline_ns_ = 0;
  std::uint32_t clock_checks_ = 0;
  int iterations_ = 0, attempts_ = 0;
  bool budget_spent_ = false, beyond_reach_ = false;
  JointVector q_, q_try_, step_, gradient_, rhs_;
  Error e_, e_try_;
  Kinematics fk_;
  Jacobian jacobian_;
  Square normal_, damped_;
  Eigen::LLT<Square> llt_;
  JointVector best_q_;
  double best_cost_ = 0.0, best_position_ = 0.0, best_orientation_ = 0.0;
  double position_error_ = 0.0, orientation_error_ = 0.0;
};

}  // namespace ftforce
