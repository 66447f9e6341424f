// python/state.hpp — the pickled state of the C++ values the Python package hands out (Chain,
// a Solver's task and options, a Result), for pickle, copy and multiprocessing: plain
// tuples of numbers, strings and lists, read back into the same values bit for bit. Room: the
// binding layer (python/), included by bindings.cpp only.
//
// Every field is listed. A field added to one of these structs must be added here too: the
// static_asserts compare each struct's size with a struct of the fields listed, so a new
// field breaks the build here instead of being dropped silently by pickle.
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/solver.hpp"
#include "ftforce/task.hpp"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

namespace ftforce::pystate {

namespace py = pybind11;

namespace detail {
// The fields each state lists, in declaration order (see the file comment).
struct JointFields {
  std::string name;
  JointType type;
  Transform before, after;
  double offset, q_min, q_max, torque_min, torque_max;
  std::optional<Inertial> inertial;
};
struct ChainFields {
  std::string name, description;
  std::vector<Joint> joints;
  Transform base, tool;
  Eigen::Vector3d gravity;
};
struct ForceTaskFields {
  Frame frame;
  std::vector<Component> components;
  std::vector<int> joints;
  double rank_tolerance;
  std::vector<double> weights;
};
struct OptionsFields {
  TaskJointVector torque_min, torque_max;
  bool no_torque_limits, gravity;
  Prefer prefer;
  double jump_tolerance, tie_tolerance;
  int max_iterations;
  bool fast_paths;
};
struct ResultFields {
  Status status;
  Strategy strategy;
  FaultSet faults;
  int rank_after;
  TaskVector jump_at_fault;
  double jump_at_fault_norm;
  TaskJointVector torque, torque_change;
  std::uint32_t locked;
  TaskVector manipulator_force, human_force, human_change, final_jump;
  double final_jump_norm;
  std::uint32_t human_saturated, human_active, torque_active, torque_violation;
  bool motor_torque_bounded;
  int iterations;
};
}  // namespace detail

static_assert(sizeof(Joint) == sizeof(detail::JointFields), "a field was added to ftforce::Joint: pickle it below");
static_assert(sizeof(Chain) == sizeof(detail::ChainFields), "a field was added to ftforce::Chain: pickle it below");
static_assert(sizeof(ForceTask) == sizeof(detail::ForceTaskFields), "a field was added to ForceTask: pickle it below");
static_assert(sizeof(SolverOptions) == sizeof(detail::OptionsFields), "a field was added to SolverOptions: pickle it below");
static_assert(sizeof(Result) == sizeof(detail::ResultFields), "a field was added to ftforce::Result: pickle it below");

inline py::tuple transform_state(const Transform& t) {
  std::vector<double> m(16);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[static_cast<std::size_t>(r * 4 + c)] = t.matrix()(r, c);
  return py::cast(m);
}

inline Transform transform_from(py::handle state) {
  const auto m = state.cast<std::vector<double>>();
  if (m.size() != 16) throw py::value_error("pickled transform: expected 16 numbers");
  Transform t = Transform::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
  return t;
}

template <class Vector>
std::vector<double> vector_state(const Vector& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

template <class Vector>
Vector vector_from(py::handle state) {
  const auto values = state.cast<std::vector<double>>();
  Vector v(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) v[static_cast<Eigen::Index>(i)] = values[i];
  return v;
}

inline py::tuple joint_state(const Joint& j) {
  py::object inertial = py::none();
  if (j.inertial) {
    std::vector<double> inertia(9);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) inertia[static_cast<std::size_t>(r * 3 + c)] = j.inertial->inertia(r, c);
    inertial = py::make_tuple(j.inertial->mass, vector_state(j.inertial->com), inertia);
  }
  return py::make_tuple(j.name, static_cast<int>(j.type), transform_state(j.before), transform_state(j.after),
                        j.offset, j.q_min, j.q_max, j.torque_min, j.torque_max, inertial);
}

inline Joint joint_from(py::handle handle) {
  const auto t = handle.cast<py::tuple>();
  if (t.size() != 10) throw py::value_error("pickled joint: expected 10 fields");
  Joint j;
  j.name = t[0].cast<std::string>();
  j.type = static_cast<JointType>(t[1].cast<int>());
  j.before = transform_from(t[2]);
  j.after = transform_from(t[3]);
  j.offset = t[4].cast<double>();
  j.q_min = t[5].cast<double>();
  j.q_max = t[6].cast<double>();
  j.torque_min = t[7].cast<double>();
  j.torque_max = t[8].cast<double>();
  if (!t[9].is_none()) {
    const auto in = t[9].cast<py::tuple>();
    Inertial inertial;
    inertial.mass = in[0].cast<double>();
    inertial.com = vector_from<Eigen::Vector3d>(in[1]);
    const auto m = in[2].cast<std::vector<double>>();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) inertial.inertia(r, c) = m.at(static_cast<std::size_t>(r * 3 + c));
    j.inertial = inertial;
  }
  return j;
}

inline py::tuple chain_state(const Chain& chain) {
  py::list joints;
  for (const Joint& j : chain.joints()) joints.append(joint_state(j));
  return py::make_tuple(chain.name(), chain.description(), joints, transform_state(chain.base()),
                        transform_state(chain.tool()), vector_state(chain.gravity()));
}

/// The Chain of a state, through the constructor's checks (a state edited by hand is still
/// a valid chain or an error).
inline Chain chain_from(const py::tuple& t) {
  if (t.size() != 6) throw py::value_error("pickled Chain: expected 6 fields");
  std::vector<Joint> joints;
  for (py::handle j : t[2].cast<py::list>()) joints.push_back(joint_from(j));
  const Chain plain(t[0].cast<std::string>(), std::move(joints), transform_from(t[3]), transform_from(t[4]),
                    t[1].cast<std::string>());
  return plain.with_gravity(vector_from<Eigen::Vector3d>(t[5]));
}

inline py::tuple task_state(const ForceTask& task) {
  std::vector<int> components;
  for (Component c : task.components) components.push_back(static_cast<int>(c));
  return py::make_tuple(static_cast<int>(task.frame), components, task.joints, task.rank_tolerance, task.weights);
}

inline ForceTask task_from(const py::tuple& t) {
  ForceTask task;
  task.frame = static_cast<Frame>(t[0].cast<int>());
  task.components.clear();
  for (int c : t[1].cast<std::vector<int>>()) task.components.push_back(static_cast<Component>(c));
  task.joints = t[2].cast<std::vector<int>>();
  task.rank_tolerance = t[3].cast<double>();
  task.weights = t[4].cast<std::vector<double>>();
  return task;
}

inline py::tuple options_state(const SolverOptions& o) {
  return py::make_tuple(vector_state(o.torque_min), vector_state(o.torque_max), o.no_torque_limits, o.gravity,
                        static_cast<int>(o.prefer), o.jump_tolerance, o.tie_tolerance, o.max_iterations,
                        o.fast_paths);
}

inline SolverOptions options_from(const py::tuple& t) {
  SolverOptions o;
  o.torque_min = vector_from<TaskJointVector>(t[0]);
  o.torque_max = vector_from<TaskJointVector>(t[1]);
  o.no_torque_limits = t[2].cast<bool>();
  o.gravity = t[3].cast<bool>();
  o.prefer = static_cast<Prefer>(t[4].cast<int>());
  o.jump_tolerance = t[5].cast<double>();
  o.tie_tolerance = t[6].cast<double>();
  o.max_iterations = t[7].cast<int>();
  o.fast_paths = t[8].cast<bool>();
  return o;
}

inline py::tuple result_state(const Result& r) {
  return py::make_tuple(
      static_cast<int>(r.status), static_cast<int>(r.strategy), py::make_tuple(r.faults.mask(), !r.faults.valid()),
      r.rank_after, vector_state(r.jump_at_fault), r.jump_at_fault_norm, vector_state(r.torque),
      vector_state(r.torque_change), r.locked, vector_state(r.manipulator_force), vector_state(r.human_force),
      vector_state(r.human_change), vector_state(r.final_jump), r.final_jump_norm, r.human_saturated,
      r.human_active, r.torque_active, r.torque_violation, r.motor_torque_bounded, r.iterations);
}

inline Result result_from(const py::tuple& t) {
  if (t.size() != 20) throw py::value_error("pickled Result: expected 20 fields");
  Result r;
  r.status = static_cast<Status>(t[0].cast<int>());
  r.strategy = static_cast<Strategy>(t[1].cast<int>());
  const auto faults = t[2].cast<py::tuple>();
  r.faults = FaultSet::from_mask(faults[0].cast<std::uint32_t>());
  if (faults[1].cast<bool>()) r.faults.add(-1);  // the invalid mark
  r.rank_after = t[3].cast<int>();
  r.jump_at_fault = vector_from<TaskVector>(t[4]);
  r.jump_at_fault_norm = t[5].cast<double>();
  r.torque = vector_from<TaskJointVector>(t[6]);
  r.torque_change = vector_from<TaskJointVector>(t[7]);
  r.locked = t[8].cast<std::uint32_t>();
  r.manipulator_force = vector_from<TaskVector>(t[9]);
  r.human_force = vector_from<TaskVector>(t[10]);
  r.human_change = vector_from<TaskVector>(t[11]);
  r.final_jump = vector_from<TaskVector>(t[12]);
  r.final_jump_norm = t[13].cast<double>();
  r.human_saturated = t[14].cast<std::uint32_t>();
  r.human_active = t[15].cast<std::uint32_t>();
  r.torque_active = t[16].cast<std::uint32_t>();
  r.torque_violation = t[17].cast<std::uint32_t>();
  r.motor_torque_bounded = t[18].cast<bool>();
  r.iterations = t[19].cast<int>();
  return r;
}

}  // namespace ftforce::pystate
