// ftforce/scenario.hpp — a scenario file (YAML): robot, pose, force task, the cooperation
// before the fault, the fault sets and the strategies to run. The format is a contract
// other tools write; docs/scenario-format.md describes every key.
// Room: I/O layer (setup). Parsing may allocate and throw; yaml-cpp is a private dependency.
//
// Conventions of the parsed values: joints are 0-based chain indices (the file numbers them
// from 1), angles are in radians (the file's `angle_unit` says what it wrote), forces in N,
// moments and torques in N m, prismatic positions in m.
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/fault.hpp"
#include "ftforce/ik.hpp"
#include "ftforce/simulation_settings.hpp"
#include "ftforce/solver.hpp"
#include "ftforce/task.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce {

/// A scenario that cannot be used. what() is one line:
/// "<source>:<line>: <key path>: <problem>", or "<source>: <key path>: <problem>" where the
/// line is not known (a missing top-level key, an unreadable file). Key paths name list
/// entries by 0-based position: `task.joints[2]` is the third entry. Control characters
/// the file put in names or keys appear escaped in what() (a newline as `\n`, other bytes
/// below 0x20 and 0x7f as `\xNN`); source() and key() keep them unescaped.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string source, int line, std::string key, std::string problem);

  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// 1-based line in the file, 0 when unknown.
  [[nodiscard]] int line() const noexcept { return line_; }
  /// The key path at fault, e.g. "human.limit[1]"; empty for whole-file problems.
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  /// The problem alone, without source, line and key.
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

 private:
  std::string source_;
  int line_;
  std::string key_;
  std::string problem_;
};

/// Unit of the angles a scenario file writes (q of revolute joints, inline DH angles).
enum class AngleUnit { Degree, Radian };
const char* to_string(AngleUnit unit) noexcept;

/// The `robot:` entry as the file gave it.
struct RobotSource {
  enum class Kind { BuiltIn, Inline, Urdf };
  Kind kind = Kind::BuiltIn;
  /// Name for output: the built-in name, the inline table's `name`, or the URDF robot name.
  std::string name;
  /// (Urdf) the path as written, and as opened: a path (relative ones resolved against the
  /// scenario file's directory), else a file of the bundled robot folder (bundled.hpp).
  std::string urdf_path;
  std::string urdf_file;
  bool urdf_bundled = false;  ///< urdf_file was found in the bundled robot folder
  /// (Urdf) the base and tip links actually used (the bundled file's arm, then the
  /// loader's defaults, when not given).
  std::string base_link;
  std::string tip_link;
  /// (Inline) the DH convention of the table.
  DhConvention convention = DhConvention::Standard;
};

/// A parsed, validated scenario: everything a Solver needs, in library units.
struct Scenario {
  std::string source;              ///< the file path, or the source name given
  RobotSource robot;
  Chain chain;
  AngleUnit angle_unit = AngleUnit::Radian;
  /// The task, resolved: `joints` lists the force joints explicitly (0-based, increasing).
  ForceTask task;
  /// The state before the fault: q in rad (m for prismatic joints), all chain joints;
  /// exactly one of manipulator_force / torque is set; human limits per component
  /// (+-infinity where the file says none).
  Cooperation state;
  SolverOptions options;
  /// Fault sets in file order (0-based chain joints, all within task.joints).
  std::vector<FaultSet> faults;
  bool all_single_faults = false;  ///< the file said `faults: all`
  int faults_up_to = 0;            ///< the file said `faults: {up_to: K}` (K), else 0
  /// Strategies in file order (default: robot_first, human_first, optimal).
  std::vector<Strategy> strategies;
  /// Non-fatal findings, one line each: URDF loader warnings, q outside a joint's range,
  /// settings that have no effect (prefer without the optimal strategy).
  std::vector<std::string> warnings;
  /// `on_unreachable: error`: a manipulator.force the arm cannot make is an error, not a
  /// warning (as `ftforce solve --strict`).
  bool unreachable_is_error = false;
  /// The line of `manipulator.force` (0: not given), for that error.
  int manipulator_force_line = 0;
  /// The number of largest magnitude in the file, where it is: named when the state
  /// overflows (values so large that the forces or torques are not finite).
  struct Largest {
    double magnitude = 0.0;
    std::string key;  ///< key path, e.g. "manipulator.force[0]"
    int line = 0;
    std::string text; ///< as written
  } largest;
  /// The `tool:` section (offset in m and rad, payload in kg and m), already applied to
  /// `chain` (Chain::with_tool): the task frame `tool` is the TCP, G(q) includes the payload.
  std::optional<Tool> tool;
  /// `pose:` given in place of `q:`: where the TCP must be, and how inverse kinematics
  /// (ftforce/ik.hpp) turned it into `state.q`.
  struct PoseGoal {
    Transform target = Transform::Identity();  ///< in the base frame; identity rotation when position_only
    bool position_only = false;                ///< no `orientation`: the position alone is matched
    FaultSet keep;                             ///< joints held at their q_seed values (0-based)
    bool has_seed = false;                     ///< `q_seed` given; else the middle of the joint ranges
    JointVector seed;                          ///< the seed used (rad, m)
    IkResult ik;                               ///< the answer, status Ok (anything else is an error)
    int line = 0;                              ///< the line of `pose`
  };
  std::optional<PoseGoal> pose;
  /// Facts a user should see beside the output, one line each (every command prints them on
  /// stderr as "ftforce: note: ..."): the q that inverse kinematics found for `pose`.
  std::vector<std::string> notes;
  /// The `simulation:` section (`ftforce simulate`, docs/simulation.md); solve, faults and
  /// sweep ignore it.
  std::optional<sim::Settings> simulation;
};

/// Reads and validates a scenario file. Throws ScenarioError (also for an unreadable file).
Scenario load_scenario_file(const std::string& path);

/// Parses scenario text. `source_name` stands for the file in messages; a relative URDF
/// path is resolved against `base_dir` (the current directory when empty).
Scenario load_scenario_string(const std::string& yaml, const std::string& source_name,
                              const std::string& base_dir);

}  // namespace ftforce
