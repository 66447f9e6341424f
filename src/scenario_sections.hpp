// src/scenario_sections.hpp — private to the library: one function per section of a scenario
// file. Each takes the reader, the section's item and what it depends on (the units, the
// chain, the task) explicitly, and returns its values: no section reads another's state, so
// the order of the calls in scenario.cpp is the order of the checks and nothing else.
// Room: scenario reader. The YAML layer is yaml_reader.hpp; the keys of every map are
// ftforce/scenario_schema.hpp's.
#pragma once

#include "ftforce/scenario.hpp"
#include "yaml_reader.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ftforce::sections {

using yaml::Item;
using yaml::Reader;

/// The file's `angle_unit`: what its angles are written in and how to turn them into rad.
struct Units {
  AngleUnit unit = AngleUnit::Radian;
  double angle_factor = 1.0;    ///< file angle unit -> rad
  std::string angle_name = "rad";
};

/// The robot model and where it came from.
struct Robot {
  RobotSource source;
  Chain chain;
  std::vector<std::string> warnings;  ///< the URDF loader's, "robot.urdf: ..."
};

/// The fault sets of `faults:`.
struct Faults {
  std::vector<FaultSet> sets;
  bool all_single = false;  ///< `faults: all`
  int up_to = 0;            ///< `faults: {up_to: K}` (K), else 0
};

// ---- helpers the sections share ------------------------------------------------------------

/// "[1, 2, 3]": 1-based joint numbers for messages.
[[nodiscard]] std::string joints_text(const std::vector<int>& joints);
/// The strategies' words (to_string of each Strategy, in order): the one list of messages.
[[nodiscard]] std::vector<std::string> strategy_words();
/// Checks a map's keys against the schema's for `map` (and `form`): ftforce/scenario_schema.hpp,
/// the one list of what each map of a scenario holds.
void check_schema_keys(const Reader& r, const Item& item, std::string_view map, std::string_view form = {});
/// A joint given by its 1-based number or its name; returns the 0-based chain index.
[[nodiscard]] int joint_ref(const Reader& r, const Item& item, const Chain& chain);

// ---- the sections, in the order scenario.cpp reads them -----------------------------------

[[nodiscard]] Units read_angle_unit(const Reader& r, const Item& root);
/// `robot:`: a built-in name, {urdf: PATH, base, tip} or an inline DH table. A relative URDF
/// path is resolved against `base_dir`.
[[nodiscard]] Robot read_robot(Reader& r, const Item& item, const Units& units, const std::string& base_dir);
/// `q:`, one per chain joint; a value outside its joint's range adds a warning.
[[nodiscard]] JointVector read_q(Reader& r, const Item& item, const Chain& chain, const Units& units,
                                 std::vector<std::string>& warnings);
/// `tool:`: the TCP offset (rpy in the file's angle unit) and the payload, checked against
/// the chain (a payload needs link masses); the caller mounts it (Chain::with_tool).
[[nodiscard]] Tool read_tool(Reader& r, const Item& item, const Chain& chain, const Units& units);
/// `pose:` in place of `q:`, with the root's `q_seed` when given: the q inverse kinematics
/// finds (an error at `pose` when it reaches no answer), the goal, and the note that says it.
struct PoseQ {
  JointVector q;
  Scenario::PoseGoal goal;
  std::string note;
};
[[nodiscard]] PoseQ read_pose(Reader& r, const Item& item, const std::optional<Item>& seed_item, const Chain& chain,
                              const Units& units, std::vector<std::string>& warnings);
/// `task:` (absent: the tool frame, forces, every joint), resolved against the chain.
[[nodiscard]] ForceTask read_task(Reader& r, const std::optional<Item>& item, const Chain& chain);
/// `manipulator:`: its force or torque into `state`, its torque limits into `options`.
void read_manipulator(Reader& r, const Item& item, const ForceTask& task, Cooperation& state, SolverOptions& options);
/// `human:`: its force and limits into `state`.
void read_human(Reader& r, const Item& item, const ForceTask& task, Cooperation& state);
[[nodiscard]] Faults read_faults(Reader& r, const Item& item, const Chain& chain, const ForceTask& task);
/// `strategies:` (absent: all three, in order).
[[nodiscard]] std::vector<Strategy> read_strategies(const Reader& r, const std::optional<Item>& item);
/// The top-level policies: `prefer`, `tie_tolerance`, `gravity`, `on_unreachable`; their
/// warnings (settings without effect) go to `scenario.warnings`.
void read_policies(Reader& r, const Item& root, const Chain& chain, Scenario& scenario);
/// `simulation:` (ftforce simulate).
[[nodiscard]] sim::Settings read_simulation(Reader& r, const Item& item, const Chain& chain, const ForceTask& task);

}  // namespace ftforce::sections
