// ftforce/sweep.hpp — what a sweep's poses and rows are, for every front end (the CLI's
// `ftforce sweep`, the Python `ftforce.sweep` and its Dask chunks): the pose specification
// as the CLI options write it (a grid, seeded samples, a path CSV), the columns, and the
// rows as CSV or JSON text, over any slice [begin, end) of the poses with their global index.
// Room: analysis layer (setup and batch work: allocates, throws std::invalid_argument with
// one line naming the option and the problem). The solving is analysis::sweep's; the
// numbers are read by ftforce/number.hpp and written by report::exact_number.
#pragma once

#include "ftforce/analysis.hpp"
#include "ftforce/scenario.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <istream>
#include <string>
#include <vector>

namespace ftforce::sweep {

/// The poses of a sweep, as the CLI's options take them: exactly one of `grid`, `samples`
/// (with an optional `seed`) and `path`.
struct PoseSpec {
  std::string grid;     ///< "J:FROM:TO:COUNT[,...]": 1-based joints, the scenario's angle unit
  std::string samples;  ///< "N": N poses uniform within the joint limits
  std::string seed;     ///< "S" (default 0), only with `samples`
  std::string path;     ///< a CSV file of poses: header [t,]q1,...,qn, or Cartesian [t,]x,y,z[,qx,qy,qz,qw]
  /// "x:FROM:TO:COUNT[,y:...][,z:...]": the TCP position (m, base frame) on a grid at the
  /// scenario's TCP orientation; axes not given stay at the scenario's TCP position.
  std::string cartesian_grid;
  /// Cartesian paths: the largest revolute joint change from one pose to the next, in the
  /// scenario's angle unit, beyond which a row is flagged (empty: 10 deg).
  std::string max_step;
  /// When set, the path CSV's contents (`path` then only names it in messages): how a
  /// worker on another machine gets the path without the file.
  bool has_path_text = false;
  std::string path_text;
};

/// Throws std::invalid_argument "give exactly one of --grid, --samples, --path,
/// --cartesian-grid", "--seed needs --samples" or "--max-step needs a Cartesian --path":
/// the checks that need no scenario.
void check_spec(const PoseSpec& spec);

/// The axes of a grid text for `chain`; std::invalid_argument naming the entry and field.
[[nodiscard]] std::vector<analysis::GridAxis> parse_grid(const std::string& text, const Chain& chain);

/// The poses of a path CSV, in the file's units.
struct PathRows {
  bool has_t = false;
  std::vector<double> t;
  std::vector<std::vector<double>> q;
  std::vector<int> lines;  ///< the file's line of each pose (1-based), for messages
};
/// Reads a path CSV from `in`; `name` names it in messages ("--path NAME:LINE: ...", cut at
/// 80 characters, control characters escaped, as every cell it echoes). A UTF-8 byte order
/// mark before the header is skipped.
[[nodiscard]] PathRows parse_path(std::istream& in, const std::string& name, int dof);
/// Reads the path CSV file `file` through read_input_file (ftforce/input.hpp: the input cap
/// of every file ftforce reads; a FIFO or a device too); std::invalid_argument when it
/// cannot be read or is larger than the cap.
[[nodiscard]] PathRows read_path(const std::string& file, int dof);

enum class Format { Csv, Json };

/// A sweep ready to run: the scenario's poses by index and the output's columns. Keeps a
/// pointer to `scenario`, which must outlive the Plan.
class Plan {
 public:
  /// Validates everything before any pose is solved: the spec (check_spec), a scenario
  /// that gives torques instead of a force ("<source>: manipulator.torque: ..."), the
  /// grid, samples, seed or path, and the Solver's own checks of the task and options.
  Plan(const Scenario& scenario, const PoseSpec& spec, bool per_fault);

  [[nodiscard]] const Scenario& scenario() const { return *scenario_; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool per_fault() const { return per_fault_; }
  [[nodiscard]] bool has_t() const { return path_.has_t; }
  /// The path's t of pose `index` (has_t()).
  [[nodiscard]] double path_t(std::size_t index) const { return path_.t[index]; }
  /// Poses given in Cartesian terms (a Cartesian path or grid): each is turned into q by
  /// inverse kinematics when the Plan is made, a path pose seeded by the previous answer so
  /// that the joint path is continuous, a grid pose by the scenario's q.
  [[nodiscard]] bool cartesian() const { return cartesian_; }
  /// Cartesian pose `index` that inverse kinematics did not reach: its row has the status
  /// `unreachable` and no answers (its q columns hold the nearest q found).
  [[nodiscard]] bool unreachable(std::size_t index) const { return cartesian_ && reached_[index] == 0; }
  /// pose, [t,] [x, y, z, [qx, qy, qz, qw,]] q1..qn, [joint_step, over_max_step,] then the
  /// summary (or, per fault, the fault set's) columns.
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  /// True for the text columns (status, *_status, *_locked, locked); the others are numbers.
  [[nodiscard]] bool text_column(std::size_t c) const { return text_[c] != 0; }
  /// Poses outside the joint limits, one line per grid entry or one for the whole path
  /// (they are solved as given, as `ftforce solve` does with a q outside its range).
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }

  /// Pose `index`: `q` in library units (rad, m), `q_out` in the scenario's units.
  void fill(std::size_t index, JointVector& q, JointVector& q_out) const;

  /// Solves poses [begin, end) (clamped to size()) with analysis::sweep; `sink` gets each
  /// outcome in pose order with its global index. Returns the poses handed to `sink`.
  std::size_t run(std::size_t begin, std::size_t end,
                  const std::function<void(const analysis::PoseOutcome&, std::size_t index)>& sink,
                  const analysis::SweepOptions& options = {}) const;

 private:
  const Scenario* scenario_;
  bool per_fault_;
  std::size_t count_ = 0;
  enum class Kind { Grid, Samples, Path } kind_ = Kind::Grid;
  friend class RowWriter;
  void solve_cartesian(const std::string& max_step);
  bool cartesian_ = false, cartesian_path_ = false, cartesian_orientation_ = false;
  std::vector<std::array<double, 7>> cartesian_values_;  // x, y, z, qx, qy, qz, qw per pose, as given
  std::vector<JointVector> ik_q_;                       // the inverse kinematics' answers (rad, m)
  std::vector<char> reached_;
  std::vector<double> step_;  // largest revolute change from the previous pose, scenario unit (NaN: none)
  double max_step_ = 0.0;     // scenario unit
  std::vector<analysis::GridAxis> axes_;
  std::vector<double> lo_, hi_;
  std::uint64_t seed_ = 0;
  PathRows path_;
  std::vector<double> factor_;  // file units -> library units, per joint
  std::vector<std::string> columns_;
  std::vector<char> text_;
  std::vector<std::string> warnings_;
};

/// The rows of a Plan as text: CSV (a header line, then one line per row) or JSON
/// (`{"columns": [...], "rows": [[...], ...]}`, empty cells null), numbers in full precision.
class RowWriter {
 public:
  RowWriter(const Plan& plan, Format format);
  /// The header (CSV) or the document's opening (JSON).
  [[nodiscard]] std::string begin() const;
  /// Appends the rows of one pose (one, or one per fault set) to `out`.
  void append(const analysis::PoseOutcome& pose, std::size_t index, std::string& out);
  /// The document's end (JSON), nothing for CSV.
  [[nodiscard]] std::string end() const;
  /// The warnings of the poses appended so far, one line each (empty: none): poses whose
  /// manipulator.force the arm cannot make (their count and the first; under the error policy
  /// their rows say force_unreachable, else their answers are for the force the arm makes).
  [[nodiscard]] std::vector<std::string> warnings() const;

 private:
  const Plan& plan_;
  bool json_;
  std::size_t rows_ = 0;
  std::size_t poses_ = 0;
  std::size_t unreachable_ = 0;        // poses whose force the arm cannot make
  std::size_t first_unreachable_ = 0;  // the first one's global index
  bool unreachable_is_error_ = false;  // they got the status force_unreachable
  std::size_t unreachable_ik_ = 0;     // Cartesian poses inverse kinematics did not reach
};

/// Poses [begin, end) of `plan` as one whole document (header, rows, end): what
/// `ftforce sweep` writes for all poses. Stops early (a partial document) when
/// options.stop is set. `warnings`, when given, receives RowWriter::warnings().
[[nodiscard]] std::string run_text(const Plan& plan, std::size_t begin, std::size_t end, Format format,
                                   const analysis::SweepOptions& options = {},
                                   std::vector<std::string>* warnings = nullptr);

}  // namespace ftforce::sweep
