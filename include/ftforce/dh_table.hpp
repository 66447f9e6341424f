// ftforce/dh_table.hpp — a DH table as a user writes it, one row of keys per joint (a scenario
// file's inline robot, Python's ftforce.dh): which keys a row takes, what each means, and the
// checks with their messages (a revolute joint's theta is its variable, masses on every link
// or none, ...). The front end only reads its values; so a table is accepted or refused, with
// the same problem text, wherever it is written.
// Room: I/O layer (setup); may allocate and throw. Depends on chain, limits, number,
// scenario_schema (the row's keys).
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/limits.hpp"
#include "ftforce/number.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ftforce::dh_table {

/// The keys of a row, in order: the scenario schema's `robot.joints[]` (scenario_schema.hpp,
/// docs/scenario-format.md, "Inline DH table"); unknown keys are the front end's error.
[[nodiscard]] const std::vector<std::string>& row_keys();

/// The unit the table's angles are written in: alpha, theta, a revolute joint's offset and
/// position limits are multiplied by `factor` (to rad); `name` is how messages call it.
struct AngleUnit {
  double factor = 1.0;
  std::string name = "rad";
};

/// One row as a front end holds it. The table asks for keys in the order of its checks.
class Row {
 public:
  virtual ~Row() = default;
  [[nodiscard]] virtual bool has(std::string_view key) = 0;
  /// The joint type: the front end reads `type` (required in a scenario file).
  [[nodiscard]] virtual JointType type() = 0;
  /// The number at `key`, which must be there ("missing required key (hint)" otherwise).
  virtual double number(std::string_view key, const std::string& hint, AllowedInfinity allowed) = 0;
  /// A joint name (non-empty text).
  [[nodiscard]] virtual std::string name(std::string_view key) = 0;
  /// Three numbers (`why` says what they are, for a wrong length).
  [[nodiscard]] virtual Eigen::Vector3d vector3(std::string_view key, const std::string& why) = 0;
  /// The limit at `key`, for limits::read.
  [[nodiscard]] virtual std::unique_ptr<limits::Value> limit(std::string_view key) = 0;
  /// What the front end adds to the joint beyond the table's keys (Python's inertia, ...),
  /// after the table's checks of this row.
  virtual void extend(Joint& joint) { (void)joint; }
  /// An error at the value of `key`, or at the whole row.
  [[noreturn]] virtual void fail(std::string_view key, const std::string& problem) = 0;
  [[noreturn]] virtual void fail_row(const std::string& problem) = 0;
};

/// The rows as a front end holds them.
class Table {
 public:
  virtual ~Table() = default;
  [[nodiscard]] virtual std::size_t size() = 0;
  /// Row i (0-based), asked for once, in order, after row i - 1 passed its checks.
  [[nodiscard]] virtual std::unique_ptr<Row> row(std::size_t i) = 0;
  /// An error at the list of rows.
  [[noreturn]] virtual void fail(const std::string& problem) = 0;
};

/// One joint from a row, checked: the DH keys the joint type needs (`a`, `alpha`, and `d`
/// for a revolute, `theta` for a prismatic joint; the joint variable's key is refused),
/// `q_min <= q_max`, the torque limit (limits.hpp, a single limit), `mass >= 0`, `com` only
/// with `mass`.
[[nodiscard]] Joint read_row(Row& row, DhConvention convention, const AngleUnit& unit);

/// The chain of a table: 1..kMaxDof rows, each by read_row; names unique ("jointN" where a
/// row gives none); every link with a mass or none. `description` goes to the Chain. Throws
/// through the Table and the Rows; std::invalid_argument from the Chain (a value it refuses,
/// e.g. one that is not finite).
[[nodiscard]] Chain read_table(Table& table, DhConvention convention, const AngleUnit& unit, const std::string& name,
                               const Transform& base, const Transform& tool, const std::string& description);

}  // namespace ftforce::dh_table
