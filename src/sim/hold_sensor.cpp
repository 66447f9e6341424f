// src/sim/hold_sensor.cpp — HoldSensor (sim/hold_sensor.hpp): the wrench on the hold from its
// constraint rows, the tool's kinematics, the wall's contact and the brakes' torques.
// Room: simulation layer, its sensor. Touches MuJoCo; fixed-size buffers after construction.
//
// Why the generalized force and not MuJoCo's efc_force: for a weld in 2.2.2 the rotation
// rows read twice the hold's moment, about the world's origin rather than the tool point
// (tests/test_simulation.cpp pins it); J^T w = -qfrc_hold is exact for every hold.
#include "hold_sensor.hpp"

#include "ftforce/simulation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <string>

namespace ftforce::sim::detail {

HoldSensor::HoldSensor(const mjModel* m, HoldType type, const ForceTask& task) : type_(type), task_(task), nv_(m->nv) {
  if (nv_ > kMaxDof) throw SimulationError("simulation: the generated model has more joints than supported");
  tool_body_ = mj_name2id(m, mjOBJ_BODY, "tool");
  hold_eq_ = mj_name2id(m, mjOBJ_EQUALITY, "hold");
  wall_geom_ = mj_name2id(m, mjOBJ_GEOM, "wall");
  if (tool_body_ < 0 || (type != HoldType::Wall && hold_eq_ < 0) || (type == HoldType::Wall && wall_geom_ < 0)) {
    throw SimulationError("simulation: the generated model lacks its tool, hold or wall");
  }
  brake_eq_.fill(-1);
  for (int i = 0; i < nv_; ++i) {
    brake_eq_[static_cast<std::size_t>(i)] = mj_name2id(m, mjOBJ_EQUALITY, ("brake" + std::to_string(i + 1)).c_str());
  }
  qfrc_.setZero(nv_);
  lock_.setZero(nv_);
}

void HoldSensor::kinematics(const mjModel* m, const mjData* d) noexcept {
  const int b = tool_body_;
  position_ = Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation_(r, c) = d->xmat[9 * b + 3 * r + c];
  }
  mj_jac(m, d, jacp_.data(), jacr_.data(), d->xpos + 3 * b, b);
}

Vector6 HoldSensor::tool_velocity(const mjData* d) const noexcept {
  Vector6 v = Vector6::Zero();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < nv_; ++c) {
      v[r] += jacp_[static_cast<std::size_t>(r * nv_ + c)] * d->qvel[c];
      v[r + 3] += jacr_[static_cast<std::size_t>(r * nv_ + c)] * d->qvel[c];
    }
  }
  return v;
}

void HoldSensor::add_wrench(const Vector6& w, double* qfrc) const noexcept {
  for (int c = 0; c < nv_; ++c) {
    double sum = 0.0;
    for (int r = 0; r < 3; ++r) {
      sum += jacp_[static_cast<std::size_t>(r * nv_ + c)] * w[r] + jacr_[static_cast<std::size_t>(r * nv_ + c)] * w[r + 3];
    }
    qfrc[c] += sum;
  }
}

void HoldSensor::read(const mjModel*, const mjData* d) noexcept {
  // The hold's generalized force on the arm, from its constraint rows (or the wall's contact rows).
  qfrc_.setZero(nv_);
  normal_force_ = 0.0;
  lock_.setZero(nv_);
  const double* efc_j = d->efc_J;
  for (int r = 0; r < d->nefc; ++r) {
    bool hold_row = false;
    if (d->efc_type[r] == mjCNSTR_EQUALITY) {
      const int id = d->efc_id[r];
      if (id == hold_eq_) {
        hold_row = true;
      } else {
        for (int j = 0; j < nv_; ++j) {
          if (id == brake_eq_[static_cast<std::size_t>(j)]) lock_[j] = d->efc_force[r] * efc_j[r * nv_ + j];
        }
      }
    }
    if (d->efc_type[r] >= mjCNSTR_CONTACT_FRICTIONLESS && wall_geom_ >= 0) {
      const mjContact& c = d->contact[d->efc_id[r]];
      hold_row = c.geom1 == wall_geom_ || c.geom2 == wall_geom_;
      // An elliptic contact's first row is its normal force.
      if (hold_row && (r == 0 || d->efc_id[r - 1] != d->efc_id[r] || d->efc_type[r - 1] != d->efc_type[r])) {
        normal_force_ += d->efc_force[r];
      }
    }
    if (!hold_row) continue;
    for (int c = 0; c < nv_; ++c) qfrc_[c] += efc_j[r * nv_ + c] * d->efc_force[r];
  }
  // The wrench at the tool point (world frame): J^T w = -qfrc_hold.
  using RowMajor3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, kMaxDof>;
  const Eigen::Map<const RowMajor3> jp(jacp_.data(), 3, nv_);
  const Eigen::Map<const RowMajor3> jr(jacr_.data(), 3, nv_);
  wrench_.setZero();
  if (type_ == HoldType::Weld) {
    Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxDof, 6> jt(nv_, 6);
    jt.leftCols<3>() = jp.transpose();
    jt.rightCols<3>() = jr.transpose();
    const Eigen::CompleteOrthogonalDecomposition<Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxDof, 6>> cod(jt);
    const JointVector rhs = -qfrc_;
    wrench_ = cod.solve(rhs);
  } else {
    // Force only: the 3 x 3 normal equations (Jp has full row rank wherever the hold is usable).
    const Eigen::Matrix3d gram = jp * jp.transpose();
    const JointVector rhs = -qfrc_;
    wrench_.head<3>() = gram.ldlt().solve(jp * rhs);
  }
}

void HoldSensor::task_force(TaskVector& out) const noexcept {
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  if (task_.frame == Frame::Tool) rot = rotation_;
  Vector6 local;
  local.head<3>() = rot.transpose() * wrench_.head<3>();
  local.tail<3>() = rot.transpose() * wrench_.tail<3>();
  const int mt = static_cast<int>(task_.components.size());
  out.resize(mt);
  for (int r = 0; r < mt; ++r) out[r] = local[static_cast<int>(task_.components[static_cast<std::size_t>(r)])];
}

std::vector<double> HoldSensor::hold_efc_force(const mjData* d) const {
  std::vector<double> raw;
  for (int r = 0; r < d->nefc; ++r) {
    if (d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == hold_eq_) raw.push_back(d->efc_force[r]);
  }
  return raw;
}

}  // namespace ftforce::sim::detail
