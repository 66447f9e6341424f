// dh_table.cpp — a DH table's rows to a Chain, with the checks every front end shares (see
// ftforce/dh_table.hpp).
#include "ftforce/dh_table.hpp"

#include "ftforce/scenario_schema.hpp"
#include "text.hpp"

#include <utility>

namespace ftforce::dh_table {
namespace {

struct ReadRow {
  DhRow row;    // the geometry, as dh::standard / dh::modified take it
  Joint joint;  // and the joint with its name, limits and inertial
};

ReadRow read(Row& row, DhConvention convention, const AngleUnit& unit) {
  ReadRow out;
  DhRow& r = out.row;
  r.type = row.type();
  const bool revolute = r.type == JointType::Revolute;
  const bool standard = convention == DhConvention::Standard;
  const std::string a_hint = standard ? "m, a_i" : "m, a_{i-1} (modified DH)";
  const std::string alpha_hint = (standard ? "alpha_i in " : "alpha_{i-1} (modified DH) in ") + unit.name;
  r.a = row.number("a", a_hint, AllowedInfinity::None);
  r.alpha = row.number("alpha", alpha_hint, AllowedInfinity::None) * unit.factor;
  if (revolute) {
    if (row.has("theta")) row.fail("theta", "a revolute joint's theta is its variable q; use 'offset' for a constant angle");
    r.d = row.number("d", "m", AllowedInfinity::None);
  } else {
    if (row.has("d")) row.fail("d", "a prismatic joint's d is its variable q; use 'offset' for a constant length");
    r.theta = row.number("theta", "the fixed angle of a prismatic joint, in " + unit.name, AllowedInfinity::None) *
              unit.factor;
  }
  // The joint variable's unit: the table's angle unit, or m.
  const double q_factor = revolute ? unit.factor : 1.0;
  if (row.has("offset")) r.offset = row.number("offset", "", AllowedInfinity::None) * q_factor;

  Joint& joint = out.joint;
  joint = dh_joint(convention, r);
  if (row.has("name")) joint.name = row.name("name");
  if (row.has("q_min")) joint.q_min = row.number("q_min", "", AllowedInfinity::Negative) * q_factor;
  if (row.has("q_max")) joint.q_max = row.number("q_max", "", AllowedInfinity::Positive) * q_factor;
  if (joint.q_min > joint.q_max) {
    row.fail_row("q_min " + echo_number(joint.q_min / q_factor) + " is greater than q_max " +
                 echo_number(joint.q_max / q_factor));
  }
  if (row.has("torque_limit")) {
    limits::Spec spec;
    spec.single = true;
    spec.side_unit = "N m";
    const std::unique_ptr<limits::Value> limit = row.limit("torque_limit");
    const limits::Bounds bounds = limits::read(*limit, spec);
    joint.torque_min = bounds.min[0];
    joint.torque_max = bounds.max[0];
  }
  const bool mass = row.has("mass");
  const bool com = row.has("com");
  if (com && !mass) row.fail("com", "a centre of mass needs the link's mass (add 'mass')");
  if (mass) {
    Inertial inertial;
    inertial.mass = row.number("mass", "", AllowedInfinity::None);
    if (inertial.mass < 0) row.fail("mass", "must be >= 0 kg, got " + echo_number(inertial.mass));
    if (com) inertial.com = row.vector3("com", "x, y, z in m in the link frame");
    joint.inertial = inertial;
  }
  row.extend(joint);
  return out;
}

}  // namespace

const std::vector<std::string>& row_keys() {
  static const std::vector<std::string> keys = scenario_schema::keys_of("robot.joints[]");
  return keys;
}

Joint read_row(Row& row, DhConvention convention, const AngleUnit& unit) {
  return read(row, convention, unit).joint;
}

Chain read_table(Table& table, DhConvention convention, const AngleUnit& unit, const std::string& name,
                 const Transform& base, const Transform& tool, const std::string& description) {
  const std::size_t n = table.size();
  if (n == 0) table.fail("the list is empty: a robot needs at least one joint");
  if (n > static_cast<std::size_t>(kMaxDof)) {
    table.fail("has " + std::to_string(n) + " joints; at most " + std::to_string(kMaxDof) + " are supported");
  }
  std::vector<std::unique_ptr<Row>> rows;
  std::vector<DhRow> geometry;
  std::vector<Joint> joints;
  int with_mass = 0;
  for (std::size_t i = 0; i < n; ++i) {
    rows.push_back(table.row(i));
    ReadRow read_row = read(*rows.back(), convention, unit);
    Joint& joint = read_row.joint;
    if (joint.name.empty()) joint.name = "joint" + std::to_string(i + 1);
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (joints[k].name == joint.name) {
        rows.back()->fail_row("joint name " + detail::in_quotes(joint.name) + " is already used by joint " +
                              std::to_string(k + 1));
      }
    }
    with_mass += joint.inertial ? 1 : 0;
    geometry.push_back(read_row.row);
    joints.push_back(std::move(joint));
  }
  if (with_mass != 0 && with_mass != static_cast<int>(joints.size())) {
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (!joints[i].inertial) {
        rows[i]->fail_row("joint " + std::to_string(i + 1) +
                          " has no mass while others have one; give every link a mass (0 for massless) or none");
      }
    }
  }
  // The geometry through the library's DH builder (its checks: finite values, the Chain's),
  // then each joint's name, limits and inertial on it.
  const Chain plain = convention == DhConvention::Standard ? dh::standard(name, geometry, base, tool, description)
                                                           : dh::modified(name, geometry, base, tool, description);
  std::vector<Joint> out = plain.joints();
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].name = joints[i].name;
    out[i].q_min = joints[i].q_min;
    out[i].q_max = joints[i].q_max;
    out[i].torque_min = joints[i].torque_min;
    out[i].torque_max = joints[i].torque_max;
    out[i].inertial = joints[i].inertial;
  }
  return Chain(name, std::move(out), base, tool, description);
}

}  // namespace ftforce::dh_table
