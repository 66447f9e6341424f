// scenario_schema.cpp — the keys of a scenario file (see ftforce/scenario_schema.hpp). The
// order within a map is the reader's order ("valid keys: ..." and "did you mean" ties); the
// docs' tables list a map's keys right after the key that holds the map.
// Room: scenario reader. Plain data and its Markdown rendering.
#include "ftforce/scenario_schema.hpp"

namespace ftforce::scenario_schema {
namespace {

// A function's static, not a global: the keys are ready whenever they are first asked for.
const std::vector<Key>& all_keys() {
  // clang-format off
  static const std::vector<Key> keys = {
  // ---- the top level -----------------------------------------------------------------------
  {"", "robot", "name, inline table or `{urdf: ...}`", "yes", "",
   "the robot model ([below](#robot))"},
  {"", "angle_unit", "`deg` \\| `rad`", "yes", "(none, on purpose)",
   "unit of revolute `q`, of inline DH angles and of revolute `q_min`/`q_max`"},
  {"", "q", "list of numbers, one per joint of the chain", "yes, or `pose`", "",
   "joint positions before the fault (revolute: `angle_unit`; prismatic: m)"},
  {"", "pose", "map", "in place of `q`", "",
   "the TCP (the tool frame; with `tool`, its TCP) in the base frame, turned into `q` by inverse kinematics "
   "(ftforce/ik.hpp: 200 seeded attempts, within the joint limits, the same q on every machine). Every command "
   "prints the q it used (`ftforce: note: pose: inverse kinematics gave q = [...]` on stderr; Python "
   "`Scenario.notes`); a pose it does not reach is an error at `pose`"},
  {"pose", "position", "list of 3 numbers", "yes", "", "x, y, z of the TCP in the base frame, m"},
  {"pose", "orientation", "map: `quaternion` or `rpy`", "no", "the position alone is matched",
   "the TCP's orientation in the base frame"},
  {"pose.orientation", "quaternion", "list `[qx, qy, qz, qw]`", "one of the two", "",
   "a unit quaternion in ROS order (normalised when within 1e-3 of unit norm)"},
  {"pose.orientation", "rpy", "list `[r, p, y]`", "one of the two", "",
   "roll, pitch, yaw in `angle_unit`, fixed axes X-Y-Z as URDF"},
  {"pose", "keep", "list of joints (numbers or names)", "no", "none",
   "joints held at their `q_seed` values (or the middle of their range) while the others reach the pose"},
  {"", "q_seed", "list, one per joint, as `q`", "no, only with `pose`", "the middle of the joint ranges",
   "where the inverse kinematics of `pose` starts: a q near the wanted answer picks the arm's branch"},
  {"", "tool", "map", "no", "no tool",
   "a tool on the chain's last frame: the task frame `tool` is its TCP, and the gravity torque includes its payload"},
  {"tool", "offset", "map", "no", "the identity", "the TCP in the chain's last frame"},
  {"tool.offset", "xyz", "list of 3 numbers", "no", "`[0, 0, 0]`", "the TCP's position, m"},
  {"tool.offset", "rpy", "list of 3 numbers", "no", "`[0, 0, 0]`",
   "the TCP's roll, pitch, yaw in `angle_unit`, fixed axes X-Y-Z as URDF"},
  {"tool", "payload", "map", "no", "none",
   "the tool and what it holds as one rigid body, merged into the last link (needs a model with link masses)"},
  {"tool.payload", "mass", "number >= 0", "yes", "", "kg"},
  {"tool.payload", "com", "list of 3 numbers", "no", "`[0, 0, 0]`", "its centre of mass in the TCP frame, m"},
  {"", "task", "map", "no", "tool frame, `[fx, fy, fz]`, all joints", "the force task"},
  {"", "manipulator", "map", "yes", "", "the manipulator's share of the force before the fault, and its torque limits"},
  {"", "human", "map", "yes", "", "the human's share of the force before the fault, and the human's limits"},
  {"", "faults", "list of fault sets, `all`, or `{up_to: K}`", "yes", "",
   "each fault set is a list of the joints locked together, e.g. `[[2]]`, `[[2], [3], [2, 3]]`; every joint must be "
   "in `task.joints`; `all` means every single-joint fault of `task.joints`, in order; `{up_to: K}` every set of "
   "1..K locked task joints, by size, then by joint numbers (`[1] [2] [3] [1,2] [1,3] [2,3]` for K = 2 of three "
   "joints); K must be a whole number in 1..(number of task joints)"},
  {"", "strategies", "list of `robot_first`, `human_first`, `optimal`", "no", "all three, in this order",
   "the paper's Strategy I, Strategy II, and Eq. (32) solved under all limits"},
  {"", "prefer", "`robot` \\| `human`", "no", "`robot`",
   "(optimal only) among equally small final jumps, `robot`: the least human change; `human`: the least torque "
   "change. Warns when `optimal` is not run"},
  {"", "gravity", "`true` \\| `false`", "no", "`true` where the model has link masses, else `false`",
   "bound the motor torque `G(q) + tau + U` (true) or `tau + U` (false). `true` on a model without masses is an "
   "error"},
  {"", "on_unreachable", "`warn` \\| `error`", "no", "`warn`",
   "what to do when the arm cannot make `manipulator.force` at this pose (`task_force_residual`, below, above 1e-6 "
   "of \\|F\\|): a warning, or an error at `manipulator.force` (as `--strict`). Applied by the library "
   "(`analysis::run`, `analysis::before_fault`, `analysis::sweep`), so `solve`, `faults`, `sweep` (per pose: the "
   "status `force_unreachable`) and Python (`solve_scenario`, `fault_table`, `sweep`) behave alike"},
  {"", "tie_tolerance", "number >= 0, finite", "no", "`1e-7`",
   "(optimal only) final jumps within `tie_tolerance * (1 + \\|F\\| + \\|dF0\\|)` of the least count as equally "
   "small, so `prefer` decides among them (docs/architecture.md); `0`: exact ties only"},
  {"", "simulation", "map", "no", "",
   "the physics simulation of one fault in time (`ftforce simulate`, [simulation.md](simulation.md)); `solve`, "
   "`faults` and `sweep` ignore it. Keys [below](#simulation)"},

  // ---- task, manipulator, human --------------------------------------------------------------
  {"task", "frame", "`tool` \\| `base`", "no", "`tool`",
   "frame of the task forces: the tool (end-effector) frame, as the paper's tables, or the base frame"},
  {"task", "components", "list of `fx fy fz mx my mz`", "no", "`[fx, fy, fz]`",
   "the wrench components the cooperation must hold, distinct and in this order"},
  {"task", "joints", "list of joints (numbers or names), or `all`", "no", "all joints",
   "the joints that produce the manipulator's force, distinct and increasing; `all`: every joint of the chain (as "
   "when the key is absent)"},
  {"task", "weights", "list of positive finite numbers, one per component", "no", "all `1`",
   "every jump norm is the weighted norm `\\|W v\\|`, `W = diag(weights)`; `optimal` minimises `\\|W dF\\|` (its "
   "later stages unchanged); the paper's strategies keep their formulas, only their norms are weighted. Needed when "
   "forces (N) and moments (N m) share a task: e.g. `[1, 1, 1, 10, 10, 10]` for a characteristic length of 0.1 m "
   "([analysis.md](analysis.md#weights))"},
  {"manipulator", "force", "list, one per component", "one of force/torque", "",
   "the manipulator's force `mF` on the task components; the torques are `tau = J_task^T mF`"},
  {"manipulator", "torque", "list, one per task joint", "one of force/torque", "",
   "the torques `tau` of `task.joints` (N m), in that order"},
  {"manipulator", "torque_limit", "a [limit](#limits): a number, a list, `{min: ..., max: ...}`, or `none`", "no",
   "the robot model's limits",
   "limits on the motor torque of each task joint (N m; N for a prismatic joint), in `task.joints` order; one "
   "number `l` is `[-l, l]` on every task joint (`50`: -50..50 N m each); `none` ignores every limit, also the "
   "model's"},
  {"human", "force", "list, one per component", "yes", "", "the human's force `hF` before the fault"},
  {"human", "limit", "a [limit](#limits): a number, a list, `{min: ..., max: ...}`, or `none`", "yes", "",
   "bound on the human's **total** force per component: `min_i <= hF_i + dh_i <= max_i`; one number `l` is "
   "`[-l, l]` on every task component (`30`: -30..30, in N on a force and in N m on a moment alike); a list "
   "`[l, ...]` is `[-l, l]` per component; `none` for no bound at all"},

  // ---- robot -----------------------------------------------------------------------------------
  {"robot", "name", "text", "no", "`inline`", "the inline robot's name, printed in outputs", "inline"},
  {"robot", "convention", "`standard` \\| `modified`", "yes", "",
   "how the table reads: standard (distal, Corke/Paul) or modified (proximal, Craig) DH", "inline"},
  {"robot", "joints", "list of joint rows", "yes", "",
   "one DH row per joint, at most `kMaxDof` (7) ([below](#inline-dh-table))", "inline"},
  {"robot", "urdf", "a path or a bundled file name", "yes", "",
   "the URDF file: a path relative to the scenario file's folder (or absolute), else a file of the bundled robot "
   "folder (`ftforce robots` lists them)", "urdf"},
  {"robot", "base", "a link name", "no", "the URDF's root link (a bundled file: its arm's base)",
   "the link the chain starts at", "urdf"},
  {"robot", "tip", "a link name", "no", "the end of the unbranched chain below `base` (a bundled file: its arm's tip)",
   "the link the chain ends at, the tool frame", "urdf"},

  // ---- an inline joint ---------------------------------------------------------------------------
  {"robot.joints[]", "type", "`revolute` \\| `prismatic`", "yes", "", "the joint type"},
  {"robot.joints[]", "name", "text, unique", "no", "`jointN`", "joint name, usable in `task.joints` and `faults`"},
  {"robot.joints[]", "a", "number", "yes", "", "m; standard: `a_i`, modified: `a_{i-1}`"},
  {"robot.joints[]", "alpha", "number", "yes", "", "`angle_unit`; standard: `alpha_i`, modified: `alpha_{i-1}`"},
  {"robot.joints[]", "d", "number", "revolute: yes; prismatic: not allowed (it is the joint variable)", "", "m"},
  {"robot.joints[]", "theta", "number", "prismatic: yes; revolute: not allowed (it is the joint variable)", "",
   "`angle_unit`"},
  {"robot.joints[]", "offset", "number", "no", "`0`", "added to `q`: `angle_unit` (revolute) or m (prismatic)"},
  {"robot.joints[]", "q_min", "number, `-.inf` for none", "no", "none",
   "position limit (`angle_unit` or m); `q` outside the limits gives a warning"},
  {"robot.joints[]", "q_max", "number, `.inf` for none", "no", "none", "position limit, `>= q_min`"},
  {"robot.joints[]", "torque_limit", "`50` (symmetric, `>= 0`) or `{min: -20, max: 30}`", "no", "none",
   "N m (N for prismatic)"},
  {"robot.joints[]", "mass", "number `>= 0`", "no", "", "kg; either every joint's link has a mass or none has"},
  {"robot.joints[]", "com", "`[x, y, z]`", "no, needs `mass`", "`[0, 0, 0]`",
   "centre of mass in m, in the link frame (DH frame i)"},

  // ---- simulation ----------------------------------------------------------------------------------
  {"simulation", "duration", "number > 0", "no", "`2.0`", "simulated time, s (at most 1e7 steps)"},
  {"simulation", "timestep", "number in (0, 0.01]", "no", "`0.001`",
   "physics step, s (and the control step unless `controller.rate` says otherwise)"},
  {"simulation", "gravity", "`true` \\| `false`", "no", "`true`",
   "the arm's weight acts in the simulation (independent of the top-level `gravity`, which bounds the motor torque)"},
  {"simulation", "hold", "map", "no", "`{type: point}` for force tasks, `{type: weld}` when the task has moments",
   "how the tool is held"},
  {"simulation", "fault", "map", "yes", "", "the fault in time"},
  {"simulation", "detection_delay", "number >= 0", "no", "`0.01`",
   "s from the fault to the controller's first compensating torque"},
  {"simulation", "strategy", "`robot_first` \\| `human_first` \\| `optimal`", "no", "`robot_first`",
   "the strategy the controller's Solver runs every control step"},
  {"simulation", "human", "map", "no", "", "the human's response"},
  {"simulation", "controller", "map", "no", "", "the controller's settings"},
  {"simulation.hold", "type", "`point` \\| `weld` \\| `wall`", "yes, in `hold`", "",
   "`point`: a ball joint at the tool point, force only; `weld`: the tool frame fixed, force and moment; `wall`: "
   "contact with a plane through the tool point. A task with `mx`/`my`/`mz` needs `weld`"},
  {"simulation.hold", "stiffness", "number > 0", "no", "`1.0e5`",
   "MuJoCo's direct soft-constraint parameters, `solref = [-stiffness, -damping]`, 1/s^2"},
  {"simulation.hold", "damping", "number >= 0", "no", "`1.0e3`", "as `stiffness`, 1/s"},
  {"simulation.hold", "normal", "3 numbers, not all 0", "yes for `wall`", "",
   "the wall's outward normal (towards the robot), base frame"},
  {"simulation.hold", "friction", "number >= 0", "no (`wall` only)", "`1.0`", "the wall's friction coefficient"},
  {"simulation.fault", "joints", "list of joints", "yes", "",
   "the failing joints (numbers or names), all in `task.joints`, distinct, not all of them"},
  {"simulation.fault", "at", "number in (0, duration)", "no", "`0.5`",
   "when the fault acts, s (after 0: the force before it is read on the steps before it)"},
  {"simulation.fault", "kind", "`task_torque_loss` \\| `torque_loss` \\| `brake`", "no", "`task_torque_loss`",
   "the joint stops giving its task torque but holds its weight share (the paper's model); the motor gives nothing; "
   "the motor gives nothing and a brake holds the joint"},
  {"simulation.fault", "brake", "map", "no (`brake` only)", "`{stiffness: 1.0e5, damping: 1.0e3}`",
   "the brake's soft constraint, as `hold`"},
  {"simulation.fault.brake", "stiffness", "number > 0", "no", "`1.0e5`", "1/s^2"},
  {"simulation.fault.brake", "damping", "number >= 0", "no", "`1.0e3`", "1/s"},
  {"simulation.human", "reaction_time", "number >= 0", "no", "`0.2`", "s after the fault before the human responds"},
  {"simulation.human", "time_constant", "number >= 0", "no", "`0.1`",
   "s, the first-order response toward the strategy's human force (within `human.limit`); 0: at once"},
  {"simulation.controller", "gravity_compensation", "`true` \\| `false`", "no", "`true`",
   "the motors add `G(q)` from the model's inertials"},
  {"simulation.controller", "ramp", "number >= 0", "no", "`0.0`",
   "s over which the compensating torque `U` is ramped in; 0: at once"},
  {"simulation.controller", "rate", "number > 0", "no", "every timestep (1 kHz at the default)",
   "Hz at which the controller's Solver runs at the measured pose; its `U` and human target are held in between. "
   "`1 / rate` must be a whole number of timesteps. `G(q)` and the joint-level stabilising terms act every "
   "timestep, as a drive's inner loop"},
  {"simulation.controller", "null_space", "`true` \\| `false`", "no", "on for redundant tasks",
   "null-space stabilisation of the task joints' self-motion"},
  {"simulation.controller", "null_stiffness", "number >= 0", "no", "`500`", "its stiffness, N m/rad"},
  {"simulation.controller", "null_damping", "number >= 0", "no", "`20`", "its damping, N m s/rad"},
};
  // clang-format on
  return keys;
}

std::string path_of(std::string_view map, std::string_view name) {
  return map.empty() ? std::string(name) : std::string(map) + "." + std::string(name);
}

// The rows of one map and, right after a key that holds a map of the same table, that map's.
void render(std::string_view map, std::string_view strip, std::string& out) {
  for (const Key& key : all_keys()) {
    if (key.map != map) continue;
    const std::string path = path_of(map, key.name);
    // Appends, not operator+ chains: GCC 12's -Wrestrict misreads those (a false positive).
    out.append("| `").append(std::string_view(path).substr(strip.size())).append("`");
    if (!key.form.empty()) out.append(key.form == "urdf" ? " (URDF)" : " (inline)");
    out.append(" |");
    for (std::string_view cell : {key.type, key.required, key.default_value, key.meaning}) {
      if (!cell.empty()) out.append(" ").append(cell);
      out.append(" |");
    }
    out.append("\n");
    // A map of its own table (robot, simulation) has its own table; task etc. follow here.
    const bool own_table = map.empty() && (key.name == "robot" || key.name == "simulation");
    if (!own_table) render(path, strip, out);
  }
}

}  // namespace

const std::vector<Key>& keys() { return all_keys(); }

std::vector<std::string> keys_of(std::string_view map, std::string_view form) {
  std::vector<std::string> out;
  for (const Key& key : all_keys()) {
    if (key.map == map && key.form == form) out.emplace_back(key.name);
  }
  return out;
}

std::string markdown_table(Table table) {
  std::string out = "| key | type | required | default | meaning |\n|---|---|---|---|---|\n";
  switch (table) {
    case Table::Top: render("", "", out); break;
    case Table::Robot: render("robot", "", out); break;
    case Table::Joint: render("robot.joints[]", "robot.joints[].", out); break;
    case Table::Simulation: render("simulation", "simulation.", out); break;
  }
  return out;
}

}  // namespace ftforce::scenario_schema
