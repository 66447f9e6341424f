// python/bindings.cpp — the `ftforce._core` extension: pybind11 bindings over the C++ core.
// Room: a binding layer only. Every number comes from the library (kinematics, Solver,
// report::to_json); this file converts arguments (with errors that name the argument and the
// expected shape), builds C++ values and copies results into numpy arrays.
// Joints are 0-based here as in the C++ API; solve_scenario's JSON is 1-based, as the CLI's.
#include "ftforce/ftforce.hpp"
#include "ftforce/analysis.hpp"
#include "ftforce/cartesian.hpp"
#include "ftforce/dh_table.hpp"
#include "ftforce/ik.hpp"
#include "ftforce/input.hpp"
#include "ftforce/limits.hpp"
#include "ftforce/optimize.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"
#include "ftforce/sweep.hpp"
#include "ftforce/threads.hpp"
#include "ftforce/urdf.hpp"

#include "state.hpp"
#include "../src/suggest.hpp"  // "did you mean" for a row's keys, as the scenario reader suggests
#include "../src/text.hpp"  // how names are quoted in messages, as the library quotes them

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace py = pybind11;
using namespace ftforce;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

py::handle status_type;  // ftforce.Status (an enum.IntEnum), set at import

py::object status_object(Status status) { return status_type(static_cast<int>(status)); }

[[noreturn]] void value_error(const std::string& message) { throw py::value_error(message); }

// Ctrl-C in a long call: the calling thread looks at Python's pending signals at most once a
// `period` (taking the GIL for it); one that is pending sets `stop` for the workers and
// `interrupted`, and the caller raises the KeyboardInterrupt PyErr_CheckSignals set.
struct SignalPoll {
  explicit SignalPoll(std::chrono::milliseconds period) : period(period) {}
  void operator()() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < period) return;
    last = now;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop.store(true);
    }
  }
  std::chrono::milliseconds period;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  std::atomic<bool> stop{false};
  bool interrupted = false;
};

std::string shape_text(const std::vector<py::ssize_t>& shape) {
  std::ostringstream out;
  out << "(";
  for (std::size_t i = 0; i < shape.size(); ++i) out << (i ? ", " : "") << shape[i];
  out << (shape.size() == 1 ? ",)" : ")");
  return out.str();
}

std::string shape_of(const py::array& a) {
  return shape_text(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
}

// Any array-like of real numbers as a C-contiguous float64 array. Refuses what numpy would
// only convert by parsing or dropping information (strings, complex, objects).
Array as_array(py::handle object, const std::string& name, const std::string& expected) {
  py::array raw;
  try {
    raw = py::module_::import("numpy").attr("asarray")(object);
  } catch (py::error_already_set&) {
    value_error(name + ": expected an array of numbers with shape " + expected);
  }
  const char kind = raw.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') {
    value_error(name + ": expected an array of numbers with shape " + expected + ", got dtype " +
                py::str(raw.dtype()).cast<std::string>());
  }
  return Array::ensure(raw);
}

// A vector of exactly `n` numbers.
Array vector_arg(py::handle object, const std::string& name, py::ssize_t n) {
  const std::string expected = shape_text({n});
  Array a = as_array(object, name, expected);
  if (a.ndim() != 1 || a.shape(0) != n) value_error(name + ": expected shape " + expected + ", got " + shape_of(a));
  return a;
}

// A matrix of shape (rows, cols); with `broadcast`, a single row (cols,) stands for every row.
// Returned with a row stride of 0 in the broadcast case (stride() says which).
struct Rows {
  Array array;
  bool broadcast = false;
  const double* row(py::ssize_t i, py::ssize_t cols) const {
    return array.data() + (broadcast ? 0 : i * cols);
  }
};

Rows rows_arg(py::handle object, const std::string& name, py::ssize_t rows, py::ssize_t cols, bool broadcast) {
  const std::string expected = shape_text({rows, cols}) + (broadcast ? " or " + shape_text({cols}) : "");
  Array a = as_array(object, name, expected);
  if (a.ndim() == 2 && a.shape(0) == rows && a.shape(1) == cols) return {a, false};
  if (broadcast && a.ndim() == 1 && a.shape(0) == cols) return {a, true};
  value_error(name + ": expected shape " + expected + ", got " + shape_of(a));
}

Transform transform_arg(py::handle object, const std::string& name) {
  Array a = as_array(object, name, "(4, 4)");
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    value_error(name + ": expected shape (4, 4), got " + shape_of(a));
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a.at(r, c);
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  const bool rigid = m.allFinite() && m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 0.0) &&
                     (rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() < 1e-9 && rot.determinant() > 0;
  if (!rigid) value_error(name + ": expected a rigid transform (rotation and translation, last row [0, 0, 0, 1])");
  Transform t = Transform::Identity();
  t.matrix() = m;
  return t;
}

template <class Vector>
py::array_t<double> to_numpy(const Vector& v, Eigen::Index expected = -1) {
  const Eigen::Index n = expected < 0 ? v.size() : expected;
  py::array_t<double> out(n);
  double* p = out.mutable_data();
  for (Eigen::Index i = 0; i < n; ++i) p[i] = v.size() == n ? v[i] : kNaN;
  return out;
}

py::array_t<double> matrix_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) view(r, c) = m(r, c);
  return out;
}

py::array_t<double> transform_numpy(const Transform& t) { return matrix_numpy(t.matrix()); }

Frame frame_arg(const std::string& frame) {
  if (frame == "tool") return Frame::Tool;
  if (frame == "base") return Frame::Base;
  value_error("frame: '" + frame + "' is not one of: tool, base");
}

Strategy strategy_arg(const std::string& name) {
  const std::optional<Strategy> s = strategy_from_string(name.c_str());
  if (!s) value_error("strategy: '" + name + "' is not one of: robot_first, human_first, optimal");
  return *s;
}

Prefer prefer_arg(const std::string& name) {
  if (name == "robot") return Prefer::Robot;
  if (name == "human") return Prefer::Human;
  value_error("prefer: '" + name + "' is not one of: robot, human");
}

std::vector<int> joint_list(py::handle object, const std::string& name) {
  if (py::isinstance<py::bool_>(object)) value_error(name + ": expected a joint index or a sequence of joint indices (0-based)");
  if (py::isinstance<py::int_>(object) || py::hasattr(object, "__index__")) {
    try {
      return {py::cast<int>(object)};
    } catch (py::cast_error&) {
    }
  }
  std::vector<int> out;
  try {
    for (py::handle item : py::iter(object)) {
      if (py::isinstance<py::bool_>(item) || !(py::isinstance<py::int_>(item) || py::hasattr(item, "__index__"))) {
        throw py::cast_error();
      }
      out.push_back(py::cast<int>(py::module_::import("operator").attr("index")(item)));
    }
  } catch (py::error_already_set&) {
    value_error(name + ": expected a joint index or a sequence of joint indices (0-based)");
  } catch (py::cast_error&) {
    value_error(name + ": expected a joint index or a sequence of joint indices (0-based)");
  }
  return out;
}

// A FaultSet from 0-based joints; an index outside [0, kMaxDof) makes the set invalid, and the
// Solver then answers Status::InvalidInput (reported in the result, not raised).
FaultSet fault_set(const std::vector<int>& joints) {
  FaultSet set;
  for (int j : joints) set.add(j);
  return set;
}

// The locked joints of a solve: a 0-based joint or a non-empty sequence of distinct ones, as
// the CLI and the scenario files take them (a joint the chain does not have stays a status).
FaultSet fault_arg(py::handle faults) {
  const std::vector<int> joints = joint_list(faults, "faults");
  if (joints.empty()) value_error("faults: the fault set is empty: name at least one locked joint (0-based)");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) {
      if (joints[k] == joints[i]) value_error("faults: joint " + std::to_string(joints[i]) + " is named twice");
    }
  }
  return fault_set(joints);
}

std::vector<std::string> component_names(const ForceTask& task) {
  std::vector<std::string> out;
  for (Component c : task.components) out.emplace_back(to_string(c));
  return out;
}

// W's diagonal: task.weights, or all 1 when the task gives none.
std::vector<double> task_weights(const ForceTask& task) {
  std::vector<double> out(task.components.size(), 1.0);
  for (std::size_t i = 0; i < out.size() && i < task.weights.size(); ++i) out[i] = task.weights[i];
  return out;
}

std::vector<std::string> joint_names(const Chain& chain) {
  std::vector<std::string> out;
  for (const Joint& j : chain.joints()) out.push_back(j.name);
  return out;
}

Eigen::VectorXd q_arg(const Chain& chain, py::handle q) {
  Array a = vector_arg(q, "q", chain.dof());
  return Eigen::Map<const Eigen::VectorXd>(a.data(), chain.dof());
}

// ---- the Solver's Python face -------------------------------------------------------------

// What solve() returns: the C++ Result plus what is needed to name its joints and components.
struct PyResult {
  Result result;
  std::vector<int> task_joints;        // chain joint of each task joint
  std::vector<std::string> components;
  std::string message;                 // why, when status < 0
  int m = 0, nt = 0;

  bool answered() const { return result.status >= Status::Ok; }
  template <class Vector>
  py::array_t<double> vec(const Vector& v, int n) const {
    if (!answered()) return to_numpy(TaskVector(), n);  // NaN: no answer
    return to_numpy(v, n);
  }
  py::list joint_flags(std::uint32_t mask, bool always = false) const {
    py::list out;
    if (!answered() && !always) return out;
    for (int i = 0; i < nt; ++i)
      if ((mask >> i) & 1u) out.append(task_joints[static_cast<std::size_t>(i)]);
    return out;
  }
  py::list component_flags(std::uint32_t mask) const {
    py::list out;
    if (!answered()) return out;
    for (int i = 0; i < m; ++i)
      if ((mask >> i) & 1u) out.append(components[static_cast<std::size_t>(i)]);
    return out;
  }
};

Cooperation make_state(const Solver& solver, py::handle q, py::handle manipulator_force, py::handle torque,
                       py::handle human_force, py::handle human_min, py::handle human_max) {
  const int m = solver.task_size(), nt = solver.task_joint_count();
  if (manipulator_force.is_none() == torque.is_none()) {
    value_error("give exactly one of manipulator_force (shape " + shape_text({m}) + ") and torque (shape " +
                shape_text({nt}) + ")");
  }
  Cooperation c;
  c.q = q_arg(solver.chain(), q);
  if (!manipulator_force.is_none()) {
    Array a = vector_arg(manipulator_force, "manipulator_force", m);
    c.manipulator_force = Eigen::Map<const Eigen::VectorXd>(a.data(), m);
  } else {
    Array a = vector_arg(torque, "torque", nt);
    c.torque = Eigen::Map<const Eigen::VectorXd>(a.data(), nt);
  }
  auto task_vector = [&](py::handle object, const char* name, double fill) {
    TaskVector v = TaskVector::Constant(m, fill);
    if (!object.is_none()) {
      Array a = vector_arg(object, name, m);
      v = Eigen::Map<const Eigen::VectorXd>(a.data(), m);
    }
    return v;
  };
  c.human_force = task_vector(human_force, "human_force", 0.0);
  c.human_min = task_vector(human_min, "human_min", -kInf);
  c.human_max = task_vector(human_max, "human_max", kInf);
  return c;
}

double number(py::handle object, const std::string& name) {
  try {
    if (py::isinstance<py::str>(object) || py::isinstance<py::bool_>(object)) throw py::cast_error();
    return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(object)));
  } catch (py::error_already_set&) {
  } catch (py::cast_error&) {
  }
  value_error(name + ": expected a number");
}

// ---- limits ----------------------------------------------------------------------------------

// A number read for a limit or a DH row: not text, not a bool, not NaN, and an infinity only
// where `allowed` says (ftforce/number.hpp, the scenario reader's messages).
double checked_number(py::handle object, const std::string& name, AllowedInfinity allowed) {
  const double value = number(object, name);
  const std::string problem = finite_problem(value, allowed);
  if (!problem.empty()) value_error(name + ": " + problem);
  return value;
}

// A limit given to Python, as limits::read asks for it (ftforce/limits.hpp, the one grammar of
// the scenario file's limits): the word "none"; a number (the symmetric limit of every entry);
// a dict {"min": ..., "max": ...} or a pair (min, max), each side a number or an array of one
// value per entry. `expected` is the message for a value of another shape.
class PyLimit final : public limits::Value {
 public:
  PyLimit(py::handle object, std::string name, std::string expected, bool side = false)
      : object_(py::reinterpret_borrow<py::object>(object)),
        name_(std::move(name)),
        expected_(std::move(expected)),
        side_(side) {}

  limits::Shape shape() override {
    if (py::isinstance<py::str>(object_)) {
      return !side_ && object_.cast<std::string>() == "none" ? limits::Shape::NoneWord : limits::Shape::Other;
    }
    if (py::isinstance<py::dict>(object_)) return side_ ? limits::Shape::Other : limits::Shape::Map;
    if (py::isinstance<py::bool_>(object_)) return limits::Shape::Other;
    if (py::isinstance<py::array>(object_)) {
      const py::array a = py::reinterpret_borrow<py::array>(object_);
      if (a.ndim() == 0) return limits::Shape::Number;
      if (side_) return limits::Shape::List;
      return a.ndim() == 1 && a.shape(0) == 2 ? limits::Shape::Map : limits::Shape::Other;
    }
    if (py::isinstance<py::sequence>(object_)) {
      if (side_) return limits::Shape::List;
      return py::len(object_) == 2 ? limits::Shape::Map : limits::Shape::Other;
    }
    if (py::isinstance<py::float_>(object_) || py::isinstance<py::int_>(object_) || py::hasattr(object_, "__float__")) {
      return limits::Shape::Number;
    }
    return limits::Shape::Other;
  }
  void check_sides() override {
    if (!py::isinstance<py::dict>(object_)) return;  // a pair has two sides and nothing else
    for (auto [key, value] : object_.cast<py::dict>()) {
      const std::string name = py::str(key);
      if (name != "min" && name != "max") value_error(name_ + "." + name + ": unknown key (expected min, max)");
    }
  }
  std::unique_ptr<limits::Value> side(bool max, const std::string& hint) override {
    const char* key = max ? "max" : "min";
    if (py::isinstance<py::dict>(object_)) {
      const py::dict map = object_.cast<py::dict>();
      if (!map.contains(key)) value_error(name_ + "." + key + ": missing required key (" + hint + ")");
      return std::make_unique<PyLimit>(map[key], name_ + "." + key, expected_, true);
    }
    const py::sequence pair = object_.cast<py::sequence>();
    return std::make_unique<PyLimit>(pair[max ? 1 : 0], name_ + (max ? "[1]" : "[0]"), expected_, true);
  }
  double number(AllowedInfinity allowed) override { return checked_number(object_, name_, allowed); }
  std::vector<double> numbers(std::size_t size, const std::string&, AllowedInfinity allowed) override {
    const auto n = static_cast<py::ssize_t>(size);
    const std::string shape = shape_text({n});
    Array a = as_array(object_, name_, "() or " + shape);
    std::vector<double> out(size);
    // (A number on a side is the grammar's: limits::read asks for it by number().)
    if (a.ndim() == 1 && a.shape(0) == n) {
      for (py::ssize_t i = 0; i < n; ++i) {
        const double value = a.at(i);
        const std::string problem = finite_problem(value, allowed);
        if (!problem.empty()) value_error(name_ + "[" + std::to_string(i) + "]: " + problem);
        out[static_cast<std::size_t>(i)] = value;
      }
    } else {
      value_error(name_ + ": expected a number or shape " + shape + ", got " + shape_of(a));
    }
    return out;
  }
  [[noreturn]] void fail(const std::string& problem) override { value_error(name_ + ": " + problem); }
  [[noreturn]] void fail_entry(std::size_t index, const std::string& problem) override {
    value_error(name_ + "[" + std::to_string(index) + "]: " + problem);
  }
  [[noreturn]] void fail_shape() override { value_error(name_ + ": " + expected_); }

 private:
  py::object object_;
  std::string name_;
  std::string expected_;
  bool side_;
};

Solver make_solver(const Chain& chain, const std::vector<std::string>& components, py::object joints,
                   const std::string& frame, py::object torque_limits, py::object gravity, const std::string& prefer,
                   py::object weights, double rank_tolerance, double jump_tolerance, double tie_tolerance,
                   int max_iterations, bool fast_paths) {
  ForceTask task;
  task.frame = frame_arg(frame);
  task.components.clear();
  for (const std::string& name : components) {
    const std::optional<Component> c = component_from_string(name);
    if (!c) value_error("components: '" + name + "' is not one of: fx, fy, fz, mx, my, mz");
    task.components.push_back(*c);
  }
  if (!joints.is_none()) {
    task.joints = joint_list(joints, "joints");
    // The C++ task reads an empty list as "all joints"; here that is None, said so.
    if (task.joints.empty()) value_error("joints: the list is empty (None means every joint of the chain)");
  }
  if (!weights.is_none()) {
    // One per component, as the scenario's task.weights (resolve_task checks that each is > 0, finite).
    const auto m = static_cast<py::ssize_t>(task.components.size());
    Array a = vector_arg(weights, "weights", m);
    task.weights.assign(a.data(), a.data() + m);
  }
  task.rank_tolerance = rank_tolerance;
  // The task joints as the Solver will use them (resolve_task throws naming the problem).
  const ForceTask resolved = resolve_task(chain, task);
  const auto nt = static_cast<py::ssize_t>(resolved.joints.size());

  SolverOptions options;
  // As the scenario's `gravity`: None means "where the model has link masses"; True on a model
  // without them is the same error as `gravity: true` in a file (never a silent tau + U).
  if (gravity.is_none()) {
    options.gravity = chain.has_inertials();
  } else {
    const bool is_bool = py::isinstance<py::bool_>(gravity) ||
                         py::isinstance(gravity, py::module_::import("numpy").attr("bool_"));
    if (!is_bool) value_error("gravity: expected None, True or False");
    options.gravity = PyObject_IsTrue(gravity.ptr()) == 1;
    if (options.gravity && !chain.has_inertials()) {
      value_error("gravity: true needs the link masses, and robot " + detail::in_quotes(chain.name()) +
                  " has none (pass gravity=False or None)");
    }
  }
  options.prefer = prefer_arg(prefer);
  options.jump_tolerance = jump_tolerance;
  options.tie_tolerance = tie_tolerance;
  options.max_iterations = max_iterations;
  options.fast_paths = fast_paths;
  if (!torque_limits.is_none()) {
    // The scenario file's grammar of limits (ftforce/limits.hpp), in Python's syntax.
    PyLimit value(torque_limits, "torque_limits",
                  "expected None, \"none\", a number (symmetric, every task joint) or a pair (min, max)");
    limits::Spec spec;
    spec.size = static_cast<std::size_t>(nt);
    for (int j : resolved.joints) spec.labels.push_back("joint " + std::to_string(j + 1));
    spec.why = "one per task joint";
    spec.side_unit = "N m per task joint";
    const limits::Bounds bounds = limits::read(value, spec);
    if (bounds.none) {
      options.no_torque_limits = true;
    } else {
      options.torque_min = Eigen::Map<const Eigen::VectorXd>(bounds.min.data(), nt);
      options.torque_max = Eigen::Map<const Eigen::VectorXd>(bounds.max.data(), nt);
    }
  }
  return Solver(chain, task, options);
}

PyResult wrap_result(const Solver& solver, const Cooperation& state, const Result& result) {
  PyResult out;
  out.result = result;
  out.task_joints = solver.task().joints;
  out.components = component_names(solver.task());
  out.m = solver.task_size();
  out.nt = solver.task_joint_count();
  if (result.status < Status::Ok) {
    out.message = report::explain(solver, state, result.status,
                                  solver.has_state() ? &result.faults : nullptr, result.strategy);
  }
  return out;
}

// ---- batch -----------------------------------------------------------------------------------

struct BatchOutput {
  std::vector<std::pair<std::string, py::array>> arrays;
  double* add(const std::string& name, py::ssize_t n, py::ssize_t cols) {
    py::array_t<double> a = cols < 0 ? py::array_t<double>(n) : py::array_t<double>({n, cols});
    arrays.emplace_back(name, a);
    return a.mutable_data();
  }
  bool* add_flags(const std::string& name, py::ssize_t n, py::ssize_t cols) {
    py::array_t<bool> a({n, cols});
    arrays.emplace_back(name, a);
    return a.mutable_data();
  }
  std::int32_t* add_ints(const std::string& name, py::ssize_t n) {
    py::array_t<std::int32_t> a(n);
    arrays.emplace_back(name, a);
    return a.mutable_data();
  }
};

// `threads=`: None (0: the library's default, the machine's cores) or a whole number within
// the thread budget (ftforce/threads.hpp), with the CLI's words.
int threads_arg(py::handle threads) {
  if (threads.is_none()) return 0;
  long long requested = 0;
  try {
    if (py::isinstance<py::bool_>(threads) || py::isinstance<py::float_>(threads)) throw py::cast_error();
    requested = py::cast<long long>(threads);
  } catch (py::cast_error&) {
    value_error("threads: expected None or a number >= 1");
  }
  if (requested < 1) value_error("threads: expected None or a number >= 1, got " + std::to_string(requested));
  try {
    return static_cast<int>(check_threads(requested, "threads:"));
  } catch (const std::invalid_argument& e) {
    value_error(e.what());
  }
}

py::dict solve_batch(const Solver& solver, py::object q, py::object manipulator_force, py::object torque,
                     py::object human_force, py::object human_min, py::object human_max, py::object faults,
                     const std::string& strategy_name, py::object threads) {
  const py::ssize_t n = solver.chain().dof(), m = solver.task_size(), nt = solver.task_joint_count();
  Array qa = as_array(q, "q", "(N, " + std::to_string(n) + ")");
  if (qa.ndim() != 2 || qa.shape(1) != n) {
    value_error("q: expected shape (N, " + std::to_string(n) + "), got " + shape_of(qa));
  }
  const py::ssize_t rows = qa.shape(0);
  if (manipulator_force.is_none() == torque.is_none()) {
    value_error("give exactly one of manipulator_force (shape " + shape_text({rows, m}) + ") and torque (shape " +
                shape_text({rows, nt}) + ")");
  }
  const bool by_force = !manipulator_force.is_none();
  const Rows effort = by_force ? rows_arg(manipulator_force, "manipulator_force", rows, m, false)
                               : rows_arg(torque, "torque", rows, nt, false);
  auto task_rows = [&](py::handle object, const char* name, double fill) {
    if (object.is_none()) return Rows{Array(std::vector<py::ssize_t>{m}), true};
    (void)fill;
    return rows_arg(object, name, rows, m, true);
  };
  Rows hf = task_rows(human_force, "human_force", 0.0);
  Rows hmin = task_rows(human_min, "human_min", -kInf);
  Rows hmax = task_rows(human_max, "human_max", kInf);
  if (human_force.is_none()) std::fill_n(hf.array.mutable_data(), m, 0.0);
  if (human_min.is_none()) std::fill_n(hmin.array.mutable_data(), m, -kInf);
  if (human_max.is_none()) std::fill_n(hmax.array.mutable_data(), m, kInf);
  const FaultSet fault = fault_arg(faults);
  const Strategy strategy = strategy_arg(strategy_name);

  int workers = threads_arg(threads);
  if (workers == 0) workers = default_threads();
  workers = static_cast<int>(std::clamp<py::ssize_t>(rows, 1, workers));

  BatchOutput out;
  std::int32_t* status = out.add_ints("status", rows);
  std::int32_t* rank_after = out.add_ints("rank_after", rows);
  std::int32_t* iterations = out.add_ints("iterations", rows);
  double* task_force = out.add("task_force", rows, m);
  double* jump_at_fault = out.add("jump_at_fault", rows, m);
  double* torque_out = out.add("torque", rows, nt);
  double* torque_change = out.add("torque_change", rows, nt);
  double* manip = out.add("manipulator_force", rows, m);
  double* human = out.add("human_force", rows, m);
  double* human_change = out.add("human_change", rows, m);
  double* final_jump = out.add("final_jump", rows, m);
  double* final_norm = out.add("final_jump_norm", rows, -1);
  bool* saturated = out.add_flags("human_saturated", rows, m);
  bool* human_active = out.add_flags("human_active", rows, m);
  bool* violation = out.add_flags("torque_violation", rows, nt);
  bool* torque_active = out.add_flags("torque_active", rows, nt);

  // One Solver copy per thread (a Solver is not thread-safe); the caller's is left untouched.
  std::vector<Solver> solvers(static_cast<std::size_t>(workers), solver);
  // Ctrl-C: the calling thread looks at Python's pending signals every 50 ms (with the GIL)
  // and stops every worker within a row.
  SignalPoll poll_signals(std::chrono::milliseconds(50));
  std::atomic<bool>& stop = poll_signals.stop;
  const bool& interrupted = poll_signals.interrupted;
  // Rows [rows * w / workers, rows * (w + 1) / workers) for worker w: the same rows per Solver
  // copy for a given thread count, whatever the timing.
  auto work = [&](int w, bool calling_thread) {
    Solver& s = solvers[static_cast<std::size_t>(w)];
    const py::ssize_t begin = rows * w / workers, end = rows * (w + 1) / workers;
    Cooperation c;
    Result r;
    for (py::ssize_t i = begin; i < end; ++i) {
      if (stop.load(std::memory_order_relaxed)) return;
      if (calling_thread) poll_signals();
      c.q = Eigen::Map<const Eigen::VectorXd>(qa.data() + i * n, n);
      if (by_force) {
        c.manipulator_force = Eigen::Map<const Eigen::VectorXd>(effort.row(i, m), m);
        c.torque.resize(0);
      } else {
        c.torque = Eigen::Map<const Eigen::VectorXd>(effort.row(i, nt), nt);
        c.manipulator_force.resize(0);
      }
      c.human_force = Eigen::Map<const Eigen::VectorXd>(hf.row(i, m), m);
      c.human_min = Eigen::Map<const Eigen::VectorXd>(hmin.row(i, m), m);
      c.human_max = Eigen::Map<const Eigen::VectorXd>(hmax.row(i, m), m);
      const Status st = s.solve(c, fault, strategy, r);
      const bool ok = st >= Status::Ok;
      status[i] = static_cast<std::int32_t>(st);
      rank_after[i] = ok ? r.rank_after : -1;
      iterations[i] = ok ? r.iterations : 0;
      final_norm[i] = ok ? r.final_jump_norm : kNaN;
      for (py::ssize_t k = 0; k < m; ++k) {
        const py::ssize_t at = i * m + k;
        task_force[at] = ok ? s.task_force()[k] : kNaN;
        jump_at_fault[at] = ok ? r.jump_at_fault[k] : kNaN;
        manip[at] = ok ? r.manipulator_force[k] : kNaN;
        human[at] = ok ? r.human_force[k] : kNaN;
        human_change[at] = ok ? r.human_change[k] : kNaN;
        final_jump[at] = ok ? r.final_jump[k] : kNaN;
        saturated[at] = ok && ((r.human_saturated >> k) & 1u);
        human_active[at] = ok && ((r.human_active >> k) & 1u);
      }
      for (py::ssize_t k = 0; k < nt; ++k) {
        const py::ssize_t at = i * nt + k;
        torque_out[at] = ok ? r.torque[k] : kNaN;
        torque_change[at] = ok ? r.torque_change[k] : kNaN;
        violation[at] = ok && ((r.torque_violation >> k) & 1u);
        torque_active[at] = ok && ((r.torque_active >> k) & 1u);
      }
    }
  };
  {
    py::gil_scoped_release release;
    std::mutex mutex;
    std::condition_variable done;
    int finished = 0;
    std::vector<std::thread> pool;
    // A thread the system will not start is ThreadStartError (RuntimeError), never a crash.
    start_workers(
        pool, workers - 1,
        [&](int w) {
          work(w, false);
          {
            std::lock_guard lock(mutex);
            ++finished;
          }
          done.notify_one();
        },
        [&] { stop.store(true); });
    work(0, true);
    std::unique_lock lock(mutex);
    while (finished < workers - 1) {
      done.wait_for(lock, std::chrono::milliseconds(50));
      lock.unlock();
      poll_signals();
      lock.lock();
    }
    lock.unlock();
    for (std::thread& t : pool) t.join();
  }
  if (interrupted) throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
  py::dict result;
  for (auto& [name, array] : out.arrays) result[py::str(name)] = array;
  return result;
}

// ---- robots ----------------------------------------------------------------------------------

JointType joint_type_arg(const std::string& name, const std::string& where) {
  if (name == "revolute") return JointType::Revolute;
  if (name == "prismatic") return JointType::Prismatic;
  value_error(where + ".type: '" + name + "' is not one of: revolute, prismatic");
}

// The keys a Python row takes beyond the scenario file's (dh_table::row_keys()): the legacy
// torque_min / torque_max (one torque_limit {min, max} by the same grammar) and the inertia.
const std::vector<std::string>& python_row_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out = dh_table::row_keys();
    for (const char* extra : {"torque_min", "torque_max", "inertia"}) out.emplace_back(extra);
    return out;
  }();
  return keys;
}

// One row of ftforce.dh, as the DH table's checks ask for it (ftforce/dh_table.hpp): the
// same checks and problem texts as an inline joint of a scenario file, at "rows[i].key". A
// row is a dict of the file's keys (`type` defaults to revolute) or [a, alpha, d, offset] of
// a revolute joint.
class PyDhRow final : public dh_table::Row {
 public:
  PyDhRow(py::handle row, std::string where) : where_(std::move(where)) {
    if (py::isinstance<py::dict>(row)) {
      dict_ = row.cast<py::dict>();
      for (auto item : dict_) {
        const std::string key = py::str(item.first);
        if (std::find(python_row_keys().begin(), python_row_keys().end(), key) == python_row_keys().end()) {
          value_error(where_ + "." + key + ": unknown key " +
                      detail::choices_hint(key, python_row_keys(), "expected one of"));
        }
      }
      return;
    }
    Array a = as_array(row, where_, "(4,) [a, alpha, d, offset] or a dict");
    if (a.ndim() != 1 || a.shape(0) != 4) {
      value_error(where_ + ": expected shape (4,) [a, alpha, d, offset] or a dict, got " + shape_of(a));
    }
    const char* names[] = {"a", "alpha", "d", "offset"};
    for (py::ssize_t i = 0; i < 4; ++i) dict_[names[i]] = py::float_(a.at(i));
  }
  bool has(std::string_view key) override {
    if (key == "torque_limit") return contains("torque_limit") || contains("torque_min") || contains("torque_max");
    return contains(key);
  }
  JointType type() override {
    if (!contains("type")) return JointType::Revolute;
    return joint_type_arg(py::str(at("type")), where_);
  }
  double number(std::string_view key, const std::string& hint, AllowedInfinity allowed) override {
    if (!contains(key)) {
      value_error(field(key) + ": missing required key" + (hint.empty() ? std::string() : " (" + hint + ")"));
    }
    return checked_number(at(key), field(key), allowed);
  }
  std::string name(std::string_view key) override {
    const py::object value = at(key);
    if (!py::isinstance<py::str>(value) || py::len(value) == 0) value_error(field(key) + ": expected a joint name");
    return value.cast<std::string>();
  }
  Eigen::Vector3d vector3(std::string_view key, const std::string&) override {
    Array a = vector_arg(at(key), field(key), 3);
    Eigen::Vector3d out;
    for (py::ssize_t i = 0; i < 3; ++i) {
      const std::string problem = finite_problem(a.at(i), AllowedInfinity::None);
      if (!problem.empty()) value_error(field(key) + "[" + std::to_string(i) + "]: " + problem);
      out[i] = a.at(i);
    }
    return out;
  }
  std::unique_ptr<limits::Value> limit(std::string_view) override {
    const std::string expected = "expected a number (symmetric limit), a pair (min, max) or {\"min\": ..., \"max\": ...}";
    const bool apart = contains("torque_min") || contains("torque_max");
    if (contains("torque_limit")) {
      if (apart) value_error(field("torque_limit") + ": give torque_limit or torque_min / torque_max, not both");
      return std::make_unique<PyLimit>(at("torque_limit"), field("torque_limit"), expected);
    }
    // torque_min / torque_max: the {min, max} form, an absent side unbounded.
    py::dict sides;
    sides["min"] = contains("torque_min") ? at("torque_min") : py::float_(-kInf);
    sides["max"] = contains("torque_max") ? at("torque_max") : py::float_(kInf);
    return std::make_unique<PyLimit>(sides, where_ + ".torque_min/torque_max", expected);
  }
  void extend(Joint& joint) override {
    if (!contains("inertia")) return;
    if (!joint.inertial) fail("inertia", "an inertia needs the link's mass (add 'mass')");
    Array a = as_array(at("inertia"), field("inertia"), "(3, 3)");
    if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) {
      value_error(field("inertia") + ": expected shape (3, 3), got " + shape_of(a));
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) joint.inertial->inertia(i, j) = a.at(i, j);
  }
  [[noreturn]] void fail(std::string_view key, const std::string& problem) override {
    value_error(field(key) + ": " + problem);
  }
  [[noreturn]] void fail_row(const std::string& problem) override { value_error(where_ + ": " + problem); }

 private:
  bool contains(std::string_view key) const { return dict_.contains(py::str(std::string(key))); }
  py::object at(std::string_view key) const { return dict_[py::str(std::string(key))]; }
  std::string field(std::string_view key) const { return where_ + "." + std::string(key); }
  py::dict dict_;
  std::string where_;
};

class PyDhTable final : public dh_table::Table {
 public:
  explicit PyDhTable(py::handle rows) {
    for (py::handle row : py::iter(rows)) rows_.append(row);
  }
  std::size_t size() override { return py::len(rows_); }
  std::unique_ptr<dh_table::Row> row(std::size_t i) override {
    return std::make_unique<PyDhRow>(rows_[i], "rows[" + std::to_string(i) + "]");
  }
  [[noreturn]] void fail(const std::string& problem) override { value_error("rows: " + problem); }

 private:
  py::list rows_;
};

// ftforce.dh: the scenario file's inline DH table (dh_table::read_table), angles in rad.
Chain make_dh(py::object rows, const std::string& convention, const std::string& name, py::object base,
              py::object tool) {
  DhConvention conv = DhConvention::Standard;
  if (convention == "modified") {
    conv = DhConvention::Modified;
  } else if (convention != "standard") {
    value_error("convention: '" + convention + "' is not one of: standard, modified");
  }
  const Transform b = base.is_none() ? Transform::Identity() : transform_arg(base, "base");
  const Transform t = tool.is_none() ? Transform::Identity() : transform_arg(tool, "tool");
  PyDhTable table(rows);
  return dh_table::read_table(table, conv, dh_table::AngleUnit{.factor = 1.0, .name = "rad"}, name, b, t,
                              std::string(to_string(conv)) + " DH table from Python");
}

[[noreturn]] void file_error(const std::string& path, const std::string& message) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    PyErr_SetString(PyExc_FileNotFoundError, message.c_str());
    throw py::error_already_set();
  }
  value_error(message);
}

Chain load_urdf(const std::string& path, const std::optional<std::string>& base, const std::optional<std::string>& tip) {
  urdf::Options options;
  if (base) options.base_link = *base;
  if (tip) options.tip_link = *tip;
  std::optional<urdf::LoadReport> loaded;
  bundled::LocatedUrdf located;  // its path stays empty when the name is found nowhere
  try {
    loaded.emplace(urdf::load_named(path, options, "", &located));  // a path, else a bundled file name
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& error) {
    file_error(located.path.empty() ? path : located.path, error.what());
  }
  for (const std::string& warning : loaded->warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
  }
  return loaded->chain;
}

py::dict frames(const Chain& chain, py::object q) {
  const Eigen::VectorXd qv = q_arg(chain, q);
  (void)tool_pose(chain, qv);  // forward_kinematics's checks (a NaN in q), with its message
  Kinematics fk;
  forward_kinematics(chain, qv, fk);
  const py::ssize_t n = chain.dof();
  py::array_t<double> motion({n, py::ssize_t{4}, py::ssize_t{4}}), link({n, py::ssize_t{4}, py::ssize_t{4}});
  auto mv = motion.mutable_unchecked<3>();
  auto lv = link.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        mv(i, r, c) = fk.motion[static_cast<std::size_t>(i)].matrix()(r, c);
        lv(i, r, c) = fk.link[static_cast<std::size_t>(i)].matrix()(r, c);
      }
  py::dict out;
  out["base"] = transform_numpy(chain.base());
  out["motion"] = motion;
  out["link"] = link;
  out["tool"] = transform_numpy(fk.tool);
  return out;
}

template <class Get>
py::tuple limit_pair(const Chain& chain, Get get) {
  py::array_t<double> lo(chain.dof()), hi(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto [a, b] = get(chain.joint(i));
    lo.mutable_data()[i] = a;
    hi.mutable_data()[i] = b;
  }
  return py::make_tuple(lo, hi);
}

// ---- scenarios -------------------------------------------------------------------------------

// A Scenario as Python holds it: the C++ value, and the text it was parsed from with its
// folder (what pickle, copy and the Dask workers re-parse; a file edited since is not read).
py::object scenario_object(Scenario scenario, const std::string& text, const std::string& base_dir) {
  py::object object = py::cast(std::move(scenario));
  object.attr("_text") = py::bytes(text);
  object.attr("_base_dir") = base_dir;
  return object;
}

// A Python signal (Ctrl-C) that interrupted a blocking read or open (EINTR) is raised as
// itself (KeyboardInterrupt), not as the read error it caused.
void raise_pending_signal() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

py::object load_scenario(const std::string& path) {
  // As load_scenario_file: the file read once (the input cap), parsed with its folder as the
  // base of a relative URDF path.
  std::string text;
  try {
    text = read_input_file(path);
  } catch (const std::exception&) {
    raise_pending_signal();
    try {
      (void)load_scenario_file(path);  // its ScenarioError names the file and the problem
    } catch (const ScenarioError& error) {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) {
        PyErr_SetString(PyExc_FileNotFoundError, error.what());
        throw py::error_already_set();
      }
      throw;
    }
    throw;
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string base_dir = parent.empty() ? std::string(".") : parent.string();
  return scenario_object(load_scenario_string(text, path, base_dir), text, base_dir);
}

// `_read_input(path)`: a file's bytes under the input cap (ftforce/input.hpp), as every reader
// of the library reads them; FileNotFoundError or ValueError "<path>: cannot read: ...".
py::bytes read_input(const std::string& path) {
  try {
    return py::bytes(read_input_file(path));
  } catch (const std::exception& e) {
    raise_pending_signal();
    const std::string message = "'" + path + "': cannot read: " + e.what();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      PyErr_SetString(PyExc_FileNotFoundError, message.c_str());
      throw py::error_already_set();
    }
    value_error(message);
  }
}

py::object optional_vector(const TaskVector& v) { return v.size() ? py::object(to_numpy(v)) : py::none(); }

// ---- fault tables and sweeps -------------------------------------------------------------

// `up_to=K` of fault_table and optimize_scenario: every set of 1..K locked task joints
// instead of the scenario's faults (None: the scenario's own), with the CLI's messages.
void set_faults_up_to(Scenario& copy, const py::object& up_to) {
  if (up_to.is_none()) return;
  int k = 0;
  try {
    if (py::isinstance<py::bool_>(up_to) || py::isinstance<py::float_>(up_to)) throw py::cast_error();
    k = py::cast<int>(up_to);
  } catch (py::cast_error&) {
    value_error("up_to: expected None or a whole number");
  }
  try {
    copy.faults = fault_sets_up_to(copy.task.joints, k);
  } catch (const std::invalid_argument& e) {
    value_error(std::string("--up-to: ") + e.what());  // the CLI's message
  }
}

// `ftforce faults --format json`: the scenario's run, ranked worst first with its summary.
py::object fault_table(const Scenario& scenario, py::object up_to, bool strict) {
  Scenario copy = scenario;
  set_faults_up_to(copy, up_to);
  std::string text;
  {
    py::gil_scoped_release release;
    analysis::Policy policy;
    policy.strict = strict;
    report::Report result = analysis::run(copy, policy);  // the scenario's policies, as the CLI's
    analysis::rank_faults(result);
    text = report::to_json(result);
  }
  return py::module_::import("json").attr("loads")(text);
}

// `ftforce optimize --format json` as a dict, with the chosen q (library units) beside it.
py::tuple optimize_scenario(const Scenario& scenario, const std::string& objective, const std::string& strategy,
                            py::object up_to) {
  Scenario copy = scenario;
  set_faults_up_to(copy, up_to);
  optimize::Options options;
  try {
    options.objective = optimize::parse_objective(objective);
  } catch (const std::invalid_argument& e) {
    value_error("objective: " + detail::in_quotes(objective) + " is " + e.what());
  }
  const std::optional<Strategy> judged = strategy_from_string(strategy.c_str());
  if (!judged) value_error("strategy: " + detail::in_quotes(strategy) + " is not one of: optimal, robot_first, human_first");
  options.strategy = *judged;
  std::string text;
  JointVector q;
  {
    py::gil_scoped_release release;
    (void)analysis::run(copy);  // the scenario's own refusals at the given q, as the CLI's
    const optimize::Outcome outcome = optimize::search(copy, options);
    text = optimize::to_json(outcome, copy);
    q = outcome.chosen.q;
  }
  return py::make_tuple(py::module_::import("json").attr("loads")(text), to_numpy(q));
}

sweep::PoseSpec pose_spec(const std::string& grid, const std::string& samples, const std::string& seed,
                          const std::string& path, py::object path_text, const std::string& cartesian_grid,
                          const std::string& max_step) {
  sweep::PoseSpec spec;
  spec.cartesian_grid = cartesian_grid;
  spec.max_step = max_step;
  spec.grid = grid;
  spec.samples = samples;
  spec.seed = seed;
  spec.path = path;
  if (!path_text.is_none()) {
    spec.has_path_text = true;
    spec.path_text = path_text.cast<std::string>();
  }
  return spec;
}

py::dict sweep_plan(const Scenario& scenario, const std::string& grid, const std::string& samples,
                    const std::string& seed, const std::string& path, py::object path_text, bool per_fault,
                    const std::string& cartesian_grid, const std::string& max_step) {
  std::optional<sweep::Plan> made;
  try {
    made.emplace(scenario, pose_spec(grid, samples, seed, path, path_text, cartesian_grid, max_step), per_fault);
  } catch (const std::exception&) {
    raise_pending_signal();  // Ctrl-C while a path FIFO was read
    throw;
  }
  const sweep::Plan& plan = *made;
  py::dict out;
  out["size"] = plan.size();
  out["warnings"] = plan.warnings();
  out["columns"] = plan.columns();
  py::list text;
  for (std::size_t c = 0; c < plan.columns().size(); ++c) {
    if (plan.text_column(c)) text.append(plan.columns()[c]);
  }
  out["text_columns"] = text;
  // What the numbers are in, for the plots' labels (ftforce.sweep keeps it in df.attrs).
  py::dict units;
  units["angle_unit"] = std::string(to_string(scenario.angle_unit));
  std::vector<std::string> types;
  for (const Joint& j : scenario.chain.joints()) types.emplace_back(to_string(j.type));
  units["joint_types"] = types;
  units["components"] = component_names(scenario.task);
  units["weights"] = task_weights(scenario.task);
  out["units"] = units;
  return out;
}

// Poses [begin, end) as the CLI's CSV (or JSON) text, solved with the GIL released. Ctrl-C
// (a pending Python signal, checked on this thread every 100 ms) stops the sweep and raises.
std::string sweep_text(const Scenario& scenario, const std::string& grid, const std::string& samples,
                       const std::string& seed, const std::string& path, py::object path_text, bool per_fault,
                       std::size_t begin, py::object end_object, int threads, const std::string& format,
                       bool strict, const std::string& cartesian_grid, const std::string& max_step) {
  if (format != "csv" && format != "json") value_error("format: '" + format + "' is not one of: csv, json");
  const sweep::Plan plan(scenario, pose_spec(grid, samples, seed, path, path_text, cartesian_grid, max_step), per_fault);
  const std::size_t end = end_object.is_none() ? plan.size() : end_object.cast<std::size_t>();
  SignalPoll poll_signals(std::chrono::milliseconds(100));
  const bool& interrupted = poll_signals.interrupted;
  analysis::SweepOptions options;
  options.threads = threads;
  options.stop = &poll_signals.stop;
  options.policy.strict = strict;
  options.progress = [&](std::size_t, std::size_t) { poll_signals(); };
  std::string text;
  std::vector<std::string> warnings;
  {
    py::gil_scoped_release release;
    text = sweep::run_text(plan, begin, end, format == "json" ? sweep::Format::Json : sweep::Format::Csv, options,
                           &warnings);
  }
  if (interrupted) throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
  // The CLI's warnings (stderr there) as UserWarning; a filter that turns them into errors raises.
  for (const std::string& warning : warnings) {
    if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0) throw py::error_already_set();
  }
  return text;
}

// The scenario's simulation as the CLI writes it: (CSV time series, summary JSON). The GIL
// is released while MuJoCo runs; SimulationError becomes the module's SimulationError.
// Ctrl-C (a pending Python signal, checked on this thread every 100 ms) stops the run and
// raises KeyboardInterrupt.
std::pair<std::string, std::string> simulate_text(const Scenario& scenario) {
  sim::Outcome outcome;
  std::atomic<bool> stop{false};
  bool interrupted = false;
  auto last = std::chrono::steady_clock::now();
  sim::RunOptions options;
  options.stop = &stop;
  options.progress = [&] {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(100)) return;
    last = now;
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop.store(true);
    }
  };
  try {
    py::gil_scoped_release release;
    outcome = sim::simulate(scenario, options);
  } catch (const sim::Interrupted&) {
    if (interrupted) throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
    throw;
  }
  return {sim::to_csv(outcome), sim::summary_json(outcome)};
}


// ---- inverse kinematics (ik.hpp, cartesian.hpp) ------------------------------------------------

py::handle ik_status_type;  // ftforce.IkStatus (an enum.IntEnum), set at import

IkOptions ik_options(bool position_only, double position_tolerance, double orientation_tolerance, double time_budget,
                     int max_attempts, int max_iterations, std::uint64_t seed) {
  IkOptions o;
  o.mode = position_only ? IkMode::Position : IkMode::Pose;
  o.position_tolerance = position_tolerance;
  o.orientation_tolerance = orientation_tolerance;
  o.time_budget = time_budget;
  o.max_attempts = max_attempts;
  o.max_iterations = max_iterations;
  o.seed = seed;
  return o;
}

// One target from a row of `width` numbers: x, y, z[, qx, qy, qz, qw] (m, unit quaternion).
Transform target_row(const double* v, py::ssize_t width, const std::string& name) {
  for (py::ssize_t i = 0; i < width; ++i) {
    if (!std::isfinite(v[i])) value_error(name + ": a value is not finite");
  }
  const Eigen::Quaterniond q = width == 7 ? cartesian::unit_quaternion(v[3], v[4], v[5], v[6], name + " qx, qy, qz, qw")
                                          : Eigen::Quaterniond::Identity();
  return cartesian::pose(Eigen::Vector3d(v[0], v[1], v[2]), q);
}

// The targets of `poses`: a (4, 4) transform, a row (7,) [x, y, z, qx, qy, qz, qw] or (3,)
// (position only), or N such rows (N, 7) / (N, 3); `single` says which was given.
std::vector<Transform> targets_arg(py::handle poses, bool position_only, bool& single) {
  const py::ssize_t width = position_only ? 3 : 7;
  const std::string expected = position_only ? "(3,) or (N, 3) [x, y, z]" : "(7,) or (N, 7) [x, y, z, qx, qy, qz, qw], or (4, 4)";
  Array a = as_array(poses, "pose", expected);
  std::vector<Transform> out;
  single = true;
  if (a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4) {
    out.push_back(transform_arg(poses, "pose"));
    single = true;
    return out;
  }
  if (a.ndim() == 1 && a.shape(0) == width) {
    out.push_back(target_row(a.data(), width, "pose"));
    return out;
  }
  if (a.ndim() == 2 && a.shape(1) == width) {
    single = false;
    for (py::ssize_t k = 0; k < a.shape(0); ++k) {
      out.push_back(target_row(a.data() + k * width, width, "pose " + std::to_string(k)));
    }
    return out;
  }
  value_error("pose: expected shape " + expected + ", got " + shape_of(a));
}

std::vector<Eigen::VectorXd> seeds_arg(const Chain& chain, py::handle q_seed, std::size_t count) {
  std::vector<Eigen::VectorXd> seeds;
  if (q_seed.is_none()) return seeds;
  const py::ssize_t n = chain.dof();
  Rows rows = rows_arg(q_seed, "q_seed", static_cast<py::ssize_t>(count), n, true);
  const std::size_t k = rows.broadcast ? 1 : count;
  for (std::size_t i = 0; i < k; ++i) {
    seeds.push_back(Eigen::Map<const Eigen::VectorXd>(rows.row(static_cast<py::ssize_t>(i), n), n));
    if (!seeds.back().allFinite()) value_error("q_seed: a value is not finite");
  }
  return seeds;
}

py::object ik_result_object(const Chain& chain, const IkResult& r);

// Solves in chunks with the GIL released; a pending Python signal between chunks stops and raises.
std::vector<IkResult> ik_solve_all(const Chain& chain, const IkOptions& options, const std::vector<Transform>& targets,
                                   const std::vector<Eigen::VectorXd>& seeds, int threads) {
  std::vector<IkResult> results;
  results.reserve(targets.size());
  const std::size_t chunk = 512;
  for (std::size_t begin = 0; begin < targets.size(); begin += chunk) {
    const std::size_t end = std::min(targets.size(), begin + chunk);
    const std::vector<Transform> part(targets.begin() + static_cast<std::ptrdiff_t>(begin),
                                      targets.begin() + static_cast<std::ptrdiff_t>(end));
    std::vector<Eigen::VectorXd> part_seeds = seeds;
    if (seeds.size() > 1) {
      part_seeds.assign(seeds.begin() + static_cast<std::ptrdiff_t>(begin), seeds.begin() + static_cast<std::ptrdiff_t>(end));
    }
    std::vector<IkResult> solved;
    {
      py::gil_scoped_release release;
      solved = cartesian::solve_all(chain, options, part, part_seeds, threads);
    }
    results.insert(results.end(), solved.begin(), solved.end());
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  return results;
}

py::object ik(const Chain& chain, py::handle poses, py::handle q_seed, bool position_only, double position_tolerance,
              double orientation_tolerance, double time_budget, int max_attempts, int max_iterations, std::uint64_t seed,
              int threads) {
  if (threads < 0) value_error("threads: must be >= 0 (0: the machine's cores)");
  if (threads > 0) {
    try {
      (void)check_threads(threads, "threads:");  // the one budget of every front end
    } catch (const std::invalid_argument& e) {
      value_error(e.what());
    }
  }
  const IkOptions options = ik_options(position_only, position_tolerance, orientation_tolerance, time_budget,
                                       max_attempts, max_iterations, seed);
  bool single = false;
  const std::vector<Transform> targets = targets_arg(poses, position_only, single);
  const std::vector<Eigen::VectorXd> seeds = seeds_arg(chain, q_seed, single ? 1 : targets.size());
  const std::vector<IkResult> results = ik_solve_all(chain, options, targets, seeds, threads);
  if (single) return ik_result_object(chain, results.front());
  const auto count = static_cast<py::ssize_t>(results.size());
  const py::ssize_t n = chain.dof();
  py::array_t<double> q({count, n}), best({count, n});
  py::array_t<double> position({count}), orientation({count});
  py::array_t<long> iterations({count}), attempts({count}), status({count});
  py::array_t<bool> ok({count});
  py::list names;
  auto vq = q.mutable_unchecked<2>();
  auto vb = best.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < count; ++k) {
    const IkResult& r = results[static_cast<std::size_t>(k)];
    const bool reached = r.status == IkStatus::Ok;
    for (py::ssize_t j = 0; j < n; ++j) {
      vb(k, j) = r.q[j];
      vq(k, j) = reached ? r.q[j] : kNaN;
    }
    position.mutable_at(k) = r.position_error;
    orientation.mutable_at(k) = r.orientation_error;
    iterations.mutable_at(k) = r.iterations;
    attempts.mutable_at(k) = r.attempts;
    status.mutable_at(k) = static_cast<long>(r.status);
    ok.mutable_at(k) = reached;
    names.append(to_string(r.status));
  }
  py::dict out;
  out["status"] = py::module_::import("numpy").attr("array")(names);
  out["ok"] = ok;
  out["q"] = q;
  out["best_q"] = best;
  out["position_error"] = position;
  out["orientation_error"] = orientation;
  out["iterations"] = iterations;
  out["attempts"] = attempts;
  return out;
}

Tool make_tool(py::handle offset, py::handle xyz, py::handle rpy, double mass, py::handle com) {
  Tool tool;
  if (!offset.is_none()) {
    if (!xyz.is_none() || !rpy.is_none()) value_error("Tool: give offset (4, 4) or xyz/rpy, not both");
    tool.offset = transform_arg(offset, "offset");
  } else {
    Eigen::Vector3d t = Eigen::Vector3d::Zero(), r = Eigen::Vector3d::Zero();
    if (!xyz.is_none()) t = Eigen::Map<const Eigen::Vector3d>(vector_arg(xyz, "xyz", 3).data());
    if (!rpy.is_none()) r = Eigen::Map<const Eigen::Vector3d>(vector_arg(rpy, "rpy", 3).data());
    tool.offset = xyz_rpy(t, r);
  }
  if (!std::isfinite(mass) || mass < 0.0) value_error("Tool: mass must be finite and >= 0 (kg)");
  tool.mass = mass;
  if (!com.is_none()) {
    tool.com = Eigen::Map<const Eigen::Vector3d>(vector_arg(com, "com", 3).data());
    if (!tool.com.allFinite()) value_error("Tool: com has a value that is not finite");
  }
  return tool;
}

py::object ik_result_object(const Chain& chain, const IkResult& r) {
  py::dict d;
  d["status"] = ik_status_type(static_cast<int>(r.status));
  d["q"] = to_numpy(r.q, chain.dof());
  d["position_error"] = r.position_error;
  d["orientation_error"] = r.orientation_error;
  d["iterations"] = r.iterations;
  d["attempts"] = r.attempts;
  d["budget_spent"] = r.budget_spent;
  d["beyond_reach"] = r.beyond_reach;
  return py::module_::import("types").attr("SimpleNamespace")(**d);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "ftforce's C++ core (pybind11). Use the `ftforce` package, which re-exports all of this.";
  m.attr("__version__") = ftforce::version();
  m.attr("MAX_DOF") = kMaxDof;
  m.attr("MAX_TASK") = kMaxTask;

  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError)
      .attr("__doc__") =
      "A scenario file that cannot be used (a ValueError): the message is '<file>:<line>: <key path>: <problem>', "
      "as the CLI prints it.";

  py::register_exception<sim::SimulationError>(m, "SimulationError", PyExc_ValueError)
      .attr("__doc__") =
      "A simulation that cannot run (a ValueError): no simulation: section, MuJoCo missing or refusing the "
      "model; one line, as the CLI prints it.";

  // Status as a Python enum.IntEnum (compares with ints: `result.status < 0`), values as C++.
  {
    py::list members;
    const std::pair<const char*, Status> kMembers[] = {
        {"Ok", Status::Ok},
        {"Degraded", Status::Degraded},
        {"IterationLimit", Status::IterationLimit},
        {"OverTorqueLimit", Status::OverTorqueLimit},
        {"InvalidInput", Status::InvalidInput},
        {"InfeasibleBeforeFault", Status::InfeasibleBeforeFault},
        {"NoState", Status::NoState},
        {"ForceUnreachable", Status::ForceUnreachable},
    };
    for (const auto& [name, st] : kMembers) members.append(py::make_tuple(name, static_cast<int>(st)));
    py::object status = py::module_::import("enum").attr("IntEnum")("Status", members, py::arg("module") = "ftforce");
    status.attr("__doc__") =
        "Outcome of a solve (C++ ftforce::Status), an IntEnum: Ok = 0 (the jump is recovered and every limit holds), "
        "Degraded = 1 (a jump remains: limits or rank), IterationLimit = 2 (optimal stopped at its cap; feasible), "
        "OverTorqueLimit = 3 (robot_first or human_first: a healthy joint's motor torque beyond its limit; the "
        "numbers stay), InvalidInput = -1 (sizes, "
        "NaN/inf, min > max, a locked joint outside the task, overflow), InfeasibleBeforeFault = -2 (the pre-fault "
        "human force or motor torque already breaks its limits), NoState = -3, ForceUnreachable = -4 (a sweep's pose "
        "whose manipulator force the arm cannot make, under on_unreachable: error or strict). Below 0: no answer.";
    m.attr("Status") = status;
    status_type = status;
    status_type.inc_ref();  // kept for the module's life
  }

  // ---- Chain
  py::class_<Chain>(m, "Chain",
                    "An immutable serial robot chain (C++ ftforce::Chain): revolute and prismatic joints, "
                    "limits, optional link inertials. Joints are 0-based. Units: m, rad, N, N m, kg.")
      .def_property_readonly("name", &Chain::name, "Robot name.")
      .def_property_readonly("description", &Chain::description, "Free text: convention and source of the data.")
      .def_property_readonly("dof", &Chain::dof, "Number of joints n.")
      .def_property_readonly("joint_names", &joint_names, "Joint names, list of n str (0-based order).")
      .def_property_readonly(
          "joint_types",
          [](const Chain& c) {
            std::vector<std::string> out;
            for (const Joint& j : c.joints()) out.emplace_back(to_string(j.type));
            return out;
          },
          "Joint types, list of n str: 'revolute' or 'prismatic'.")
      .def_property_readonly(
          "limits", [](const Chain& c) { return limit_pair(c, [](const Joint& j) { return std::pair{j.q_min, j.q_max}; }); },
          "Position limits (lower, upper): two arrays of shape (n,), rad or m; -inf/inf where the model has none.")
      .def_property_readonly(
          "torque_limits",
          [](const Chain& c) { return limit_pair(c, [](const Joint& j) { return std::pair{j.torque_min, j.torque_max}; }); },
          "Motor torque limits (min, max): two arrays of shape (n,), N m (N for prismatic); -inf/inf where none.")
      .def_property_readonly("has_inertials", &Chain::has_inertials,
                             "True when every link has mass data (gravity_torque is then defined).")
      .def_property_readonly("gravity", [](const Chain& c) { return to_numpy(c.gravity()); },
                             "Gravity acceleration in the base frame, shape (3,), m/s^2.")
      .def_property_readonly("base", [](const Chain& c) { return transform_numpy(c.base()); },
                             "World (base) frame to the frame before joint 0, shape (4, 4).")
      .def_property_readonly("tool", [](const Chain& c) { return transform_numpy(c.tool()); },
                             "Last link frame to the tool frame, shape (4, 4).")
      .def(
          "with_tool",
          [](const Chain& c, py::object t) {
            if (py::isinstance<Tool>(t)) return c.with_tool(t.cast<Tool>());
            return c.with_tool(transform_arg(t, "tool"));
          },
          py::arg("tool"),
          "A copy with a tool: a Tool mounts its TCP offset on the current tool frame and adds its payload to "
          "the last link (the gravity torque includes it); a (4, 4) transform replaces the tool transform.")
      .def("with_base", [](const Chain& c, py::object t) { return c.with_base(transform_arg(t, "base")); },
           py::arg("base"), "A copy with another base transform (4, 4).")
      .def(
          "with_gravity",
          [](const Chain& c, py::object g) {
            Array a = vector_arg(g, "gravity", 3);
            return c.with_gravity(Eigen::Map<const Eigen::Vector3d>(a.data()));
          },
          py::arg("gravity"), "A copy with another gravity vector, shape (3,), base frame, m/s^2.")
      .def(
          "forward_kinematics", [](const Chain& c, py::object q) { return transform_numpy(tool_pose(c, q_arg(c, q))); },
          py::arg("q"),
          "Tool pose at q: q shape (n,) in rad (m for prismatic joints); returns the (4, 4) homogeneous "
          "transform of the tool frame in the base frame (translation in m).")
      .def(
          "jacobian",
          [](const Chain& c, py::object q, const std::string& frame) {
            return matrix_numpy(jacobian(c, q_arg(c, q), frame_arg(frame)));
          },
          py::arg("q"), py::arg("frame") = "tool",
          "Geometric Jacobian at q, shape (6, n): rows [vx vy vz wx wy wz] of the tool origin, expressed "
          "in frame 'tool' (Corke's jacobn) or 'base' (jacob0). tau = J.T @ F for a wrench F at the tool.")
      .def(
          "gravity_torque", [](const Chain& c, py::object q) { return to_numpy(gravity_torque(c, q_arg(c, q))); },
          py::arg("q"),
          "Gravity torque G(q), shape (n,), N m (N for prismatic): what the motors give to hold the arm still. "
          "ValueError when the model has no link inertials.")
      .def("frames", &frames, py::arg("q"),
           "Every frame at q, for drawing: dict with 'base' (4, 4), 'motion' (n, 4, 4) (joint i's motion frame: "
           "z is its axis), 'link' (n, 4, 4) (link frame i) and 'tool' (4, 4), all in the base (world) frame.")
      .def(py::pickle([](const Chain& c) { return pystate::chain_state(c); },
                      [](const py::tuple& t) { return pystate::chain_from(t); }))
      .def("__copy__", [](const Chain& c) { return Chain(c); })
      .def("__deepcopy__", [](const Chain& c, py::handle) { return Chain(c); }, py::arg("memo"))
      .def("__repr__", [](const Chain& c) {
        return "<ftforce.Chain '" + c.name() + "', " + std::to_string(c.dof()) + " joints>";
      });

  m.def("robot", &robots::by_name, py::arg("name"),
        "A built-in robot by name (see robot_names()), e.g. robot('puma560'). ValueError for an unknown name.");
  m.def("robot_names", &robots::names, "Names of the built-in robots, in listing order.");
  m.def("load_urdf", &load_urdf, py::arg("path"), py::arg("base") = py::none(), py::arg("tip") = py::none(),
        "A Chain from a URDF file, given as a path or as the name of a bundled file (e.g. "
        "'ur-noetic_ur5e.urdf'; the CLI's `ftforce robots` lists them): the serial path from link `base` "
        "to link `tip` (defaults: a bundled file's arm, else the root and the unique tip). Loader warnings "
        "become UserWarning. FileNotFoundError for a name found nowhere (the message lists where it looked), "
        "ValueError for a file or request that cannot be used.");
  m.def("dh", &make_dh, py::arg("rows"), py::arg("convention") = "standard", py::arg("name") = "dh",
        py::arg("base") = py::none(), py::arg("tool") = py::none(),
        "A Chain from a DH table (one row per joint). A row is a dict with keys a (m), alpha (rad), d (m), "
        "theta (rad, fixed angle of a prismatic joint), offset (rad or m), type ('revolute' | 'prismatic'), "
        "and optionally name, q_min, q_max, torque_limit or torque_min/torque_max, mass (kg), com (3,) (m), "
        "inertia (3, 3) (kg m^2); or 4 numbers [a, alpha, d, offset] of a revolute joint. convention: "
        "'standard' (distal, Corke) or 'modified' (Craig: a and alpha are a_{i-1}, alpha_{i-1}). Each row is "
        "checked as a scenario file's inline joint, with the same messages (a revolute joint's theta, a "
        "prismatic joint's d, mass on every link or none, ...).");


  // ---- Tool and inverse kinematics
  {
    py::list members;
    members.append(py::make_tuple("InvalidInput", -1));
    members.append(py::make_tuple("Ok", 0));
    members.append(py::make_tuple("NotReached", 1));
    py::object st = py::module_::import("enum").attr("IntEnum")("IkStatus", members, py::arg("module") = "ftforce");
    st.attr("__doc__") =
        "Outcome of an inverse kinematics solve (C++ ftforce::IkStatus): Ok = 0 (the TCP is within both tolerances "
        "of the target, by forward kinematics at q), NotReached = 1 (no attempt reached it within the budget; q is "
        "the best found), InvalidInput = -1 (a target or seed that is not finite, a held joint outside the chain "
        "or its limits).";
    m.attr("IkStatus") = st;
    ik_status_type = st;
    ik_status_type.inc_ref();
  }
  py::class_<Tool>(m, "Tool",
                   "A tool on a chain's tool frame (C++ ftforce::Tool): the TCP offset and the payload it carries. "
                   "Tool(xyz=(3,), rpy=(3,), mass=0.0, com=(3,)) or Tool(offset=(4, 4), ...): xyz in m, rpy in rad "
                   "(fixed axes X-Y-Z, as URDF), mass in kg, com (the payload's centre of mass) in m in the TCP frame. "
                   "Chain.with_tool(tool) mounts it.")
      .def(py::init(&make_tool), py::arg("offset") = py::none(), py::arg("xyz") = py::none(),
           py::arg("rpy") = py::none(), py::arg("mass") = 0.0, py::arg("com") = py::none())
      .def_property_readonly("offset", [](const Tool& t) { return transform_numpy(t.offset); },
                             "The TCP in the chain's tool frame, shape (4, 4).")
      .def_property_readonly("mass", [](const Tool& t) { return t.mass; }, "Payload mass, kg.")
      .def_property_readonly("com", [](const Tool& t) { return to_numpy(t.com); },
                             "Payload centre of mass in the TCP frame, shape (3,), m.")
      .def("__repr__", [](const Tool& t) {
        std::ostringstream out;
        out << "<ftforce.Tool offset xyz [" << t.offset.translation().transpose() << "], mass " << t.mass << " kg>";
        return out.str();
      });

  py::class_<IkSolver>(m, "IkSolver",
                       "Inverse kinematics for one chain (C++ ftforce::IkSolver): damped least squares within the "
                       "joint limits, from the seed, then seeded random restarts within the time budget. "
                       "IkSolver(chain, position_only=False, position_tolerance=1e-9, orientation_tolerance=1e-9, "
                       "time_budget=0.005, max_attempts=0, max_iterations=100, seed=1). A pose is a (4, 4) "
                       "transform or [x, y, z, qx, qy, qz, qw] ([x, y, z] with position_only), base frame, m.")
      .def(py::init([](const Chain& chain, bool position_only, double pt, double ot, double budget, int attempts,
                       int iterations, std::uint64_t seed) {
             return IkSolver(chain, ik_options(position_only, pt, ot, budget, attempts, iterations, seed));
           }),
           py::arg("chain"), py::arg("position_only") = false, py::arg("position_tolerance") = 1e-9,
           py::arg("orientation_tolerance") = 1e-9, py::arg("time_budget") = 0.005, py::arg("max_attempts") = 0,
           py::arg("max_iterations") = 100, py::arg("seed") = 1)
      .def_property_readonly("chain", &IkSolver::chain, "The chain it solves for (a copy).")
      .def_property_readonly("middle", [](const IkSolver& s) { return to_numpy(s.middle()); },
                             "The default seed: the middle of the joint ranges, shape (n,).")
      .def_property_readonly("reach", &IkSolver::reach,
                             "Upper bound on the TCP's distance from the first joint's origin, m.")
      .def(
          "solve",
          [](IkSolver& s, py::handle pose, py::handle q_seed, py::handle held) {
            bool single = false;
            const std::vector<Transform> t = targets_arg(pose, s.options().mode == IkMode::Position, single);
            if (!single) value_error("pose: one pose here (ftforce.ik solves many)");
            const Eigen::VectorXd seed = q_seed.is_none() ? Eigen::VectorXd(s.middle()) : q_arg(s.chain(), q_seed);
            const FaultSet held_set = fault_set(held.is_none() ? std::vector<int>{} : joint_list(held, "held"));
            IkResult r;
            {
              py::gil_scoped_release release;
              s.solve(t.front(), seed, held_set, r);
            }
            return ik_result_object(s.chain(), r);
          },
          py::arg("pose"), py::arg("q_seed") = py::none(), py::arg("held") = py::none(),
          "One solve: a SimpleNamespace(status (IkStatus), q (n,) (the answer, or the best found when not "
          "reached; always within the limits), position_error (m), orientation_error (rad; NaN position-only), "
          "iterations, attempts, budget_spent, beyond_reach). held: joints (0-based) kept at their q_seed values.")
      .def(
          "solve_distinct",
          [](IkSolver& s, py::handle pose, py::handle q_seed, py::handle held, int max_solutions, double min_distance) {
            bool single = false;
            const std::vector<Transform> t = targets_arg(pose, s.options().mode == IkMode::Position, single);
            if (!single) value_error("pose: one pose here");
            if (max_solutions < 1 || max_solutions > 10000) value_error("max_solutions: must be in 1..10000");
            const Eigen::VectorXd seed = q_seed.is_none() ? Eigen::VectorXd(s.middle()) : q_arg(s.chain(), q_seed);
            const FaultSet held_set = fault_set(held.is_none() ? std::vector<int>{} : joint_list(held, "held"));
            std::vector<IkResult> found(static_cast<std::size_t>(max_solutions));
            int count = 0;
            {
              py::gil_scoped_release release;
              count = s.solve_distinct(t.front(), seed, held_set, found, min_distance);
            }
            if (count < 0) value_error("solve_distinct: invalid input (a held joint outside the chain or its limits, or min_distance < 0)");
            py::list out;
            for (int k = 0; k < count; ++k) out.append(ik_result_object(s.chain(), found[static_cast<std::size_t>(k)]));
            return out;
          },
          py::arg("pose"), py::arg("q_seed") = py::none(), py::arg("held") = py::none(), py::arg("max_solutions") = 8,
          py::arg("min_distance") = 1e-3,
          "Up to max_solutions answers that reach the pose, each farther than min_distance (max over the joints, "
          "rad or m) from the others: a 6-joint arm's branches, points of a redundant arm's self-motion (hold a "
          "joint with held). Spends the whole budget unless the list fills up. A list of the namespaces solve returns.");

  m.def("ik", &ik, py::arg("chain"), py::arg("poses"), py::arg("q_seed") = py::none(), py::arg("position_only") = false,
        py::arg("position_tolerance") = 1e-9, py::arg("orientation_tolerance") = 1e-9, py::arg("time_budget") = 0.005,
        py::arg("max_attempts") = 0, py::arg("max_iterations") = 100, py::arg("seed") = 1, py::arg("threads") = 0,
        "Inverse kinematics of one pose or many, as `ftforce ik`. poses: (4, 4), (7,) [x, y, z, qx, qy, qz, qw] or "
        "(N, 7) (base frame, m, unit quaternions in ROS order); with position_only (3,) or (N, 3). q_seed: (n,) for "
        "all or (N, n) per pose (default: the middle of the joint ranges). One pose gives what IkSolver.solve "
        "gives; N poses a dict of arrays: status (str), ok (bool), q (N, n) (NaN rows where not reached), best_q, "
        "position_error, orientation_error, iterations, attempts. Solved in C++ threads (threads=0: the machine's "
        "cores) with the GIL released; the answers do not depend on the thread count.");

  // ---- Result
  py::class_<PyResult>(m, "Result",
                       "One solve's answer (C++ ftforce::Result). Vectors over task components have shape (m,), over "
                       "task joints (nt,) in task order; jumps are dF = F~ - F (after minus before), N and N m. "
                       "When status < 0 there is no answer: every array is NaN and `message` says why.")
      .def_property_readonly("status", [](const PyResult& r) { return status_object(r.result.status); },
                             "A Status (IntEnum; < 0: no answer).")
      .def_property_readonly("status_name", [](const PyResult& r) { return std::string(to_string(r.result.status)); },
                             "The status as the JSON output names it: 'ok', 'degraded', ...")
      .def_property_readonly("message", [](const PyResult& r) { return r.message; },
                             "Why there is no answer (status < 0), as the CLI says it; '' otherwise.")
      .def_property_readonly("strategy", [](const PyResult& r) { return std::string(to_string(r.result.strategy)); },
                             "'robot_first', 'human_first' or 'optimal'.")
      .def_property_readonly("faults", [](const PyResult& r) { return r.result.faults.joints(); },
                             "The locked joints, 0-based chain indices.")
      .def_property_readonly("rank_after", [](const PyResult& r) { return r.result.rank_after; }, "Rank of Pk.")
      .def_property_readonly("jump_at_fault", [](const PyResult& r) { return r.vec(r.result.jump_at_fault, r.m); },
                             "dF0 = -P_k tau_k, the jump before any compensation, shape (m,).")
      .def_property_readonly("torque", [](const PyResult& r) { return r.vec(r.result.torque, r.nt); },
                             "tau + U after compensation, shape (nt,), N m (locked joints: tau, unchanged).")
      .def_property_readonly("torque_change", [](const PyResult& r) { return r.vec(r.result.torque_change, r.nt); },
                             "U, shape (nt,), N m (zero for locked joints).")
      .def_property_readonly("manipulator_force",
                             [](const PyResult& r) { return r.vec(r.result.manipulator_force, r.m); },
                             "Pk (tau + U), the arm's force afterwards, shape (m,).")
      .def_property_readonly("human_force", [](const PyResult& r) { return r.vec(r.result.human_force, r.m); },
                             "hF + dh, the human's total force afterwards, shape (m,).")
      .def_property_readonly("human_change", [](const PyResult& r) { return r.vec(r.result.human_change, r.m); },
                             "dh, shape (m,).")
      .def_property_readonly("final_jump", [](const PyResult& r) { return r.vec(r.result.final_jump, r.m); },
                             "dF after compensation, shape (m,).")
      .def_property_readonly("final_jump_norm",
                             [](const PyResult& r) { return r.answered() ? r.result.final_jump_norm : kNaN; },
                             "Euclidean norm of final_jump.")
      .def_property_readonly("locked", [](const PyResult& r) { return r.joint_flags(r.result.locked, true); },
                             "Locked task joints, as 0-based chain joints.")
      .def_property_readonly("human_saturated", [](const PyResult& r) { return r.component_flags(r.result.human_saturated); },
                             "Components (names) where the human is at a limit and wanted more.")
      .def_property_readonly("human_active", [](const PyResult& r) { return r.component_flags(r.result.human_active); },
                             "(optimal) components (names) where the human is at a bound.")
      .def_property_readonly("torque_active", [](const PyResult& r) { return r.joint_flags(r.result.torque_active); },
                             "(optimal) 0-based chain joints at a torque bound.")
      .def_property_readonly("torque_violation",
                             [](const PyResult& r) { return r.joint_flags(r.result.torque_violation); },
                             "0-based chain joints whose motor torque leaves its limits.")
      .def_property_readonly("motor_torque_bounded", [](const PyResult& r) { return r.result.motor_torque_bounded; },
                             "True: limits bound G + tau + U; False: tau + U.")
      .def_property_readonly("iterations", [](const PyResult& r) { return r.result.iterations; },
                             "(optimal) active-set iterations, all stages.")
      .def(py::pickle(
          [](const PyResult& r) {
            return py::make_tuple(pystate::result_state(r.result), r.task_joints, r.components, r.message, r.m, r.nt);
          },
          [](const py::tuple& t) {
            if (t.size() != 6) throw py::value_error("pickled Result: expected 6 fields");
            PyResult r;
            r.result = pystate::result_from(t[0].cast<py::tuple>());
            r.task_joints = t[1].cast<std::vector<int>>();
            r.components = t[2].cast<std::vector<std::string>>();
            r.message = t[3].cast<std::string>();
            r.m = t[4].cast<int>();
            r.nt = t[5].cast<int>();
            return r;
          }))
      .def("__copy__", [](const PyResult& r) { return PyResult(r); })
      .def("__deepcopy__", [](const PyResult& r, py::handle) { return PyResult(r); }, py::arg("memo"))
      .def("__repr__", [](const PyResult& r) {
        std::ostringstream out;
        out << "<ftforce.Result " << to_string(r.result.strategy) << " " << to_string(r.result.status);
        if (r.answered()) out << ", final_jump_norm=" << r.result.final_jump_norm;
        out << ">";
        return out.str();
      });

  // ---- Solver
  py::class_<Solver>(m, "Solver",
                     "Fault compensation for one robot and one force task (C++ ftforce::Solver). Holds a copy of the "
                     "chain. Joints are 0-based chain indices; forces in N, moments and torques in N m.")
      .def(py::init(&make_solver), py::arg("chain"),
           py::arg("components") = std::vector<std::string>{"fx", "fy", "fz"},
           py::arg("joints") = py::make_tuple(0, 1, 2), py::arg("frame") = "tool",
           py::arg("torque_limits") = py::none(), py::arg("gravity") = py::none(), py::arg("prefer") = "robot",
           py::arg("weights") = py::none(), py::kw_only(), py::arg("rank_tolerance") = 1e-10,
           py::arg("jump_tolerance") = 1e-9, py::arg("tie_tolerance") = 1e-7, py::arg("max_iterations") = 0, py::arg("fast_paths") = true,
           "components: task wrench components in the order fx fy fz mx my mz (a subsequence). joints: 0-based "
           "chain joints that produce the force, increasing (None: all). frame: 'tool' or 'base'. torque_limits: "
           "None (the model's), 'none' (no limits) or (min, max), each a number or shape (nt,). gravity: True "
           "bounds the motor torque G + tau + U (needs link masses: ValueError without them, as gravity: true "
           "in a scenario), False tau + U, None (default) True where the model has masses. prefer: 'robot' or "
           "'human' (optimal's tie-break). weights: None (all 1) or one positive weight per component, as the "
           "scenario's task.weights: every jump norm is ||W v|| and optimal minimises ||W dF||. ValueError names "
           "a bad argument.")
      .def_property_readonly("chain", &Solver::chain, "A copy of the Solver's chain.")
      .def_property_readonly("components", [](const Solver& s) { return component_names(s.task()); },
                             "Task components, list of m str.")
      .def_property_readonly("joints", [](const Solver& s) { return s.task().joints; },
                             "Task joints, 0-based chain indices (nt).")
      .def_property_readonly("frame", [](const Solver& s) { return std::string(to_string(s.task().frame)); },
                             "'tool' or 'base'.")
      .def_property_readonly("task_size", &Solver::task_size, "m, the number of task components.")
      .def_property_readonly("task_joint_count", &Solver::task_joint_count, "nt, the number of task joints.")
      .def_property_readonly("torque_min", [](const Solver& s) { return to_numpy(s.torque_min()); },
                             "Torque lower bounds in force, shape (nt,) (-inf: none).")
      .def_property_readonly("torque_max", [](const Solver& s) { return to_numpy(s.torque_max()); },
                             "Torque upper bounds in force, shape (nt,) (inf: none).")
      .def_property_readonly("motor_torque_bounded", &Solver::motor_torque_bounded,
                             "True when the limits bound G + tau + U.")
      .def_property_readonly("has_state", &Solver::has_state, "True after a solve whose state was valid.")
      .def_property_readonly("task_force", [](const Solver& s) { return s.has_state() ? py::object(to_numpy(s.task_force())) : py::none(); },
                             "F = P tau + hF of the last valid state, shape (m,) (None before).")
      .def_property_readonly("task_pinv", [](const Solver& s) {
            return s.has_state() ? py::object(matrix_numpy(s.task_pinv())) : py::none(); },
                             "P = pinv(J_task^T) of the last valid state, shape (m, nt) (None before).")
      .def_property_readonly("rank", [](const Solver& s) { return s.has_state() ? s.rank() : -1; },
                             "Rank of P in the last valid state (-1 before).")
      .def(
          "solve",
          [](Solver& s, py::object q, py::object manipulator_force, py::object torque, py::object human_force,
             py::object human_min, py::object human_max, py::object faults, const std::string& strategy) {
            const Cooperation state = make_state(s, q, manipulator_force, torque, human_force, human_min, human_max);
            const FaultSet fault = fault_arg(faults);
            const Strategy st = strategy_arg(strategy);
            Result result;
            s.solve(state, fault, st, result);
            return wrap_result(s, state, result);
          },
          py::arg("q"), py::kw_only(), py::arg("manipulator_force") = py::none(), py::arg("torque") = py::none(),
          py::arg("human_force") = py::none(), py::arg("human_min") = py::none(), py::arg("human_max") = py::none(),
          py::arg("faults"), py::arg("strategy") = "optimal",
          "Solve one fault from one state. q: shape (n,), rad / m. Exactly one of manipulator_force (m,) "
          "(then torque = J_task^T manipulator_force) and torque (nt,). human_force (m,) (default 0), "
          "human_min / human_max (m,): bounds on the human's total force (default -inf / inf). faults: a "
          "0-based joint or a sequence of them, locked together. strategy: 'robot_first', 'human_first' or "
          "'optimal'. Returns a Result; a status < 0 is reported in it, not raised.")
      .def("solve_batch", &solve_batch, py::arg("q"), py::kw_only(), py::arg("manipulator_force") = py::none(),
           py::arg("torque") = py::none(), py::arg("human_force") = py::none(), py::arg("human_min") = py::none(),
           py::arg("human_max") = py::none(), py::arg("faults"), py::arg("strategy") = "optimal",
           py::arg("threads") = py::none(),
           "Solve N states at once in C++ threads with the GIL released (one Solver copy per thread; this "
           "Solver is left as it was). q (N, n); manipulator_force (N, m) or torque (N, nt); human_force, "
           "human_min, human_max (N, m) or (m,). Returns a dict of arrays with first axis N: status, "
           "rank_after, iterations (int32), task_force, jump_at_fault, manipulator_force, human_force, "
           "human_change, final_jump (N, m), torque, torque_change (N, nt), final_jump_norm (N,), and flags "
           "human_saturated, human_active (N, m), torque_violation, torque_active (N, nt) (bool). Rows with "
           "status < 0 are NaN / False. Row i equals solve() on row i.")
      .def(py::pickle(
          // The robot, task and options; not the last state (the next solve sets one).
          [](const Solver& s) {
            return py::make_tuple(pystate::chain_state(s.chain()), pystate::task_state(s.task()),
                                  pystate::options_state(s.options()));
          },
          [](const py::tuple& t) {
            if (t.size() != 3) throw py::value_error("pickled Solver: expected 3 fields");
            return Solver(pystate::chain_from(t[0].cast<py::tuple>()), pystate::task_from(t[1].cast<py::tuple>()),
                          pystate::options_from(t[2].cast<py::tuple>()));
          }))
      .def("__copy__", [](const Solver& s) { return Solver(s); })
      .def("__deepcopy__", [](const Solver& s, py::handle) { return Solver(s); }, py::arg("memo"))
      .def("__repr__", [](const Solver& s) {
        return "<ftforce.Solver '" + s.chain().name() + "', " + std::to_string(s.task_size()) + " components, " +
               std::to_string(s.task_joint_count()) + " joints>";
      });

  // ---- Scenario
  py::class_<Scenario>(m, "Scenario", py::dynamic_attr(),
                       "A parsed, validated scenario file (C++ ftforce::Scenario), in library units: joints 0-based, "
                       "angles in rad, forces in N, torques in N m. Pickled and copied as the text it was read "
                       "from (a file edited since is not read again; a relative URDF path is resolved against the "
                       "scenario's folder, which the unpickling process must see).")
      .def_property_readonly("source", [](const Scenario& s) { return s.source; }, "The file path.")
      .def_property_readonly("robot", [](const Scenario& s) { return s.robot.name; }, "Robot name for output.")
      .def_property_readonly("chain", [](const Scenario& s) { return s.chain; }, "The robot Chain.")
      .def_property_readonly("components", [](const Scenario& s) { return component_names(s.task); },
                             "Task components (m).")
      .def_property_readonly("joints", [](const Scenario& s) { return s.task.joints; },
                             "Task joints, 0-based chain indices (nt).")
      .def_property_readonly("frame", [](const Scenario& s) { return std::string(to_string(s.task.frame)); },
                             "'tool' or 'base'.")
      .def_property_readonly("q", [](const Scenario& s) { return to_numpy(s.state.q); }, "Joint values (n,), rad / m.")
      .def_property_readonly("weights", [](const Scenario& s) { return task_weights(s.task); },
                             "The task's weights, one per component (all 1 unless task.weights gives them): every "
                             "jump norm is ||W dF||.")
      .def_property_readonly("angle_unit", [](const Scenario& s) { return std::string(to_string(s.angle_unit)); },
                             "'deg' or 'rad': the unit the file wrote its angles in (and the sweep's q columns use).")
      .def_property_readonly("manipulator_force", [](const Scenario& s) { return optional_vector(s.state.manipulator_force); },
                             "The manipulator's force (m,), or None when the file gives torques.")
      .def_property_readonly("torque", [](const Scenario& s) {
            return s.state.torque.size() ? py::object(to_numpy(s.state.torque)) : py::none(); },
                             "The task joints' torques (nt,), or None when the file gives a force.")
      .def_property_readonly("human_force", [](const Scenario& s) { return to_numpy(s.state.human_force); },
                             "The human's force before the fault, shape (m,), N / N m.")
      .def_property_readonly("human_min", [](const Scenario& s) { return to_numpy(s.state.human_min); },
                             "Lower bound on the human's total force, shape (m,) (-inf: none).")
      .def_property_readonly("human_max", [](const Scenario& s) { return to_numpy(s.state.human_max); },
                             "Upper bound on the human's total force, shape (m,) (inf: none).")
      .def_property_readonly("faults", [](const Scenario& s) {
            std::vector<std::vector<int>> out;
            for (const FaultSet& f : s.faults) out.push_back(f.joints());
            return out; },
                             "Fault sets in file order, each a list of 0-based chain joints.")
      .def_property_readonly("strategies", [](const Scenario& s) {
            std::vector<std::string> out;
            for (Strategy st : s.strategies) out.emplace_back(to_string(st));
            return out; },
                             "Strategies in file order.")
      .def_property_readonly("prefer", [](const Scenario& s) { return std::string(to_string(s.options.prefer)); },
                             "Optimal's tie-break: 'robot' or 'human'.")
      .def_property_readonly("gravity", [](const Scenario& s) { return s.options.gravity; },
                             "True: torque limits bound the motor torque G + tau + U (when the model has inertials).")
      .def_property_readonly("warnings", [](const Scenario& s) { return s.warnings; }, "Non-fatal findings, one line each.")
      .def_property_readonly("notes", [](const Scenario& s) { return s.notes; },
                             "Facts beside the output, one line each: the q inverse kinematics found for pose:.")
      .def("solver", [](const Scenario& s) { return Solver(s.chain, s.task, s.options); },
           "A Solver with the scenario's robot, task and options (torque limits, gravity, prefer).")
      .def("state", [](const Scenario& s) {
            py::dict d;
            d["q"] = to_numpy(s.state.q);
            if (s.state.manipulator_force.size()) d["manipulator_force"] = to_numpy(s.state.manipulator_force);
            else d["torque"] = to_numpy(s.state.torque);
            d["human_force"] = to_numpy(s.state.human_force);
            d["human_min"] = to_numpy(s.state.human_min);
            d["human_max"] = to_numpy(s.state.human_max);
            return d; },
           "The state before the fault as keyword arguments of Solver.solve: solver.solve(**sc.state(), faults=..., strategy=...).")
      .def("__reduce__",
           [](py::object self) {
             if (!py::hasattr(self, "_text")) throw py::type_error("this Scenario holds no source text to pickle");
             const std::string base_dir = std::filesystem::absolute(self.attr("_base_dir").cast<std::string>()).string();
             // A Python function (a pybind11 one pickles its capsule, not itself by name).
             return py::make_tuple(py::module_::import("ftforce").attr("_scenario_from_text"),
                                   py::make_tuple(self.attr("_text"), self.cast<const Scenario&>().source, base_dir));
           })
      .def("__copy__",
           [](py::object self) {
             py::object copy = py::cast(Scenario(self.cast<const Scenario&>()));
             copy.attr("__dict__").attr("update")(self.attr("__dict__"));
             return copy;
           })
      .def("__deepcopy__",
           [](py::object self, py::handle) {
             py::object copy = py::cast(Scenario(self.cast<const Scenario&>()));
             copy.attr("__dict__").attr("update")(self.attr("__dict__"));
             return copy;
           },
           py::arg("memo"))
      .def("__repr__", [](const Scenario& s) { return "<ftforce.Scenario '" + s.source + "', robot '" + s.robot.name + "'>"; });

  m.def(
      "load_scenario_text",
      [](py::object text, const std::string& source, const std::string& base_dir) {
        // The file's bytes, UTF-8 or not (as the CLI reads them), or a str (encoded as UTF-8).
        if (!py::isinstance<py::bytes>(text) && !py::isinstance<py::str>(text)) {
          throw py::type_error("text: expected bytes or str");
        }
        const std::string bytes = text.cast<std::string>();
        return scenario_object(load_scenario_string(bytes, source, base_dir), bytes, base_dir);
      },
      py::arg("text"), py::arg("source"), py::arg("base_dir") = "",
      "Parse scenario text (what a Dask worker gets): `source` names it in messages, a relative URDF path "
      "is resolved against `base_dir`. ScenarioError (a ValueError) names the source, line and key.");
  m.def("fault_table", &fault_table, py::arg("scenario"), py::arg("up_to") = py::none(), py::arg("strict") = false,
        "The document of `ftforce faults --format json` as a dict: solve's document with faults[] ranked "
        "worst first and a `summary`. up_to: every set of 1..K locked task joints instead of the scenario's "
        "fault sets. The scenario's policies apply as in the CLI (on_unreachable: error, or strict=True as "
        "--strict, raises ScenarioError for a force the arm cannot make).");
  m.def("_optimize", &optimize_scenario, py::arg("scenario"), py::arg("objective") = "worst_final_jump",
        py::arg("strategy") = "optimal", py::arg("up_to") = py::none(),
        "(document, q): `ftforce optimize --format json` as a dict and the chosen q (rad, m).");
  m.def("_sweep_plan", &sweep_plan, py::arg("scenario"), py::arg("grid"), py::arg("samples"), py::arg("seed"),
        py::arg("path"), py::arg("path_text"), py::arg("per_fault"), py::arg("cartesian_grid") = "",
        py::arg("max_step") = "",
        "Validates a sweep (the CLI's checks and messages, as ValueError) and returns {size, columns, "
        "text_columns}.");
  m.def("_simulate_text", &simulate_text, py::arg("scenario"),
        "The scenario's simulation (its simulation: section, docs/simulation.md) as (the CSV of `ftforce "
        "simulate`, the JSON of `ftforce simulate --summary --format json`). Use ftforce.simulate.");
  m.def("_sweep_text", &sweep_text, py::arg("scenario"), py::arg("grid"), py::arg("samples"), py::arg("seed"),
        py::arg("path"), py::arg("path_text"), py::arg("per_fault"), py::arg("begin") = 0,
        py::arg("end") = py::none(), py::arg("threads") = 0, py::arg("format") = "csv", py::arg("strict") = false,
        py::arg("cartesian_grid") = "", py::arg("max_step") = "",
        "Poses [begin, end) of a sweep as the text `ftforce sweep` writes (header included, global pose "
        "indices), solved in C++ threads (threads <= 0: the machine's cores) with the GIL released. The "
        "CLI's warnings (poses whose force the arm cannot make) are issued as UserWarning; strict: as --strict.");
  m.def("_read_input", &read_input, py::arg("path"),
        "The bytes of the file at `path`, read under the input cap of every file ftforce reads "
        "(FTFORCE_MAX_INPUT_BYTES, 16 MiB by default; a FIFO or a device too). FileNotFoundError, or "
        "ValueError naming the path and the problem.");
  m.def("max_threads", &max_threads,
        "The thread budget of sweep(threads=) and Solver.solve_batch(threads=): 4 per core of the machine.");
  m.def("_threads_arg", &threads_arg, py::arg("threads"),
        "threads= checked as the C++ front ends check it: None -> 0 (the machine's cores), else a whole number "
        "within max_threads(); ValueError otherwise.");
  m.def(
      "_document_table",
      [](const std::string& json, const std::string& format) {
        if (format == "markdown") return report::document_to_markdown(json);
        if (format == "latex") return report::document_to_latex(json);
        value_error("format: '" + format + "' is not one of: markdown, latex");
      },
      py::arg("document"), py::arg("format"),
      "A document's JSON text (solve's or faults') as `--format markdown|latex` writes it. Use "
      "ftforce.to_markdown / to_latex. ValueError names the key of a text that is not such a document.");
  m.def("load_scenario", &load_scenario, py::arg("path"),
        "Read and validate a scenario file (docs/scenario-format.md). ScenarioError (a ValueError) names "
        "the file, line and key; FileNotFoundError for a missing file.");
  m.def(
      "solve_scenario",
      [](const Scenario& s, bool strict) {
        analysis::Policy policy;
        policy.strict = strict;
        const std::string text = report::to_json(analysis::run(s, policy));  // the scenario's policies
        return py::module_::import("json").attr("loads")(text);
      },
      py::arg("scenario"), py::arg("strict") = false,
      "Run a scenario as `ftforce solve --format json` does and return that JSON document as a dict (1-based "
      "joints, infinite limits as None). The document is complete even where some answers failed: each "
      "result, and the state before the fault, carries its own status and message, as in the CLI. The "
      "scenario's policies apply as in the CLI: on_unreachable: error (or strict=True, as --strict) raises "
      "ScenarioError for a force the arm cannot make, and so does a state whose numbers overflow.");
}
