// ftforce/limits.hpp — the one grammar of limits, for every front end that reads them (the
// scenario file's human.limit, manipulator.torque_limit and an inline joint's torque_limit;
// Python's Solver(torque_limits=...) and dh(...)'s torque_limit): which forms a limit may
// take, which infinity each side may be, and the checks with their messages. The front end
// only says what its value looks like and reads its numbers; so the same limit is accepted
// or refused, with the same problem text, wherever it is written.
// Room: I/O layer (setup); may allocate and throw. Depends on number.hpp only.
#pragma once

#include "ftforce/number.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace ftforce::limits {

/// What a limits value looks like in its front end.
enum class Shape {
  NoneWord,  ///< the word none: no bound at all
  Number,    ///< one number
  List,      ///< a list of numbers
  Map,       ///< min and max given apart (YAML {min, max}; Python's pair (min, max))
  Other,     ///< anything else
};

/// One limits value as a front end holds it (a YAML node, a Python object). The grammar asks
/// for its shape and its numbers in the order its checks need them; the front end converts
/// (with its own messages for wrong types and sizes) and places every error at the value.
class Value {
 public:
  virtual ~Value() = default;
  [[nodiscard]] virtual Shape shape() = 0;
  /// (Map) refuses keys other than min and max.
  virtual void check_sides() = 0;
  /// (Map) the min side (`max` false) or the max side; a missing one is an error naming `hint`.
  [[nodiscard]] virtual std::unique_ptr<Value> side(bool max, const std::string& hint) = 0;
  /// One number that may be the `allowed` infinity (the front end refuses a non-number).
  virtual double number(AllowedInfinity allowed) = 0;
  /// Exactly `size` numbers; `why` says where the size comes from, for a wrong length.
  virtual std::vector<double> numbers(std::size_t size, const std::string& why, AllowedInfinity allowed) = 0;
  /// An error at this value, or at entry `index` of its list.
  [[noreturn]] virtual void fail(const std::string& problem) = 0;
  [[noreturn]] virtual void fail_entry(std::size_t index, const std::string& problem) = 0;
  /// This shape is not taken here: the front end's "expected ..., got ..." in its syntax.
  [[noreturn]] virtual void fail_shape() = 0;
};

/// Where a limit stands.
struct Spec {
  /// Entries bounded (task components, task joints); 1 for one joint's limit.
  std::size_t size = 1;
  /// One joint's limit: a number or {min, max} of numbers, no list, no none.
  bool single = false;
  /// The entries' names for "fy: min 30 is greater than max 20" (empty for a single limit).
  std::vector<std::string> labels;
  /// Where the size comes from, for a list of the wrong length ("one per task component, ...").
  std::string why;
  /// The unit of a side, for a missing side's hint: "N per component", "N m per task joint", "N m".
  std::string side_unit;
  /// Appended to the problem of a negative symmetric limit in a list (e.g. a pointer to the
  /// {min, max} form).
  std::string negative_hint;
};

/// A limit as read: `none` (no bound at all, the word none), else min and max per entry,
/// infinite where there is no bound.
struct Bounds {
  bool none = false;
  std::vector<double> min;
  std::vector<double> max;
};

/// Reads a limit by the grammar (docs/scenario-format.md, "Limits"): `none`; one number
/// >= 0, the symmetric limit of every entry; a list of symmetric limits >= 0 (`.inf` for no
/// bound); `{min, max}` with min <= max per entry, each side a list or one number for every
/// entry (`-.inf` / `.inf` for no bound); for a single limit, a number >= 0 or `{min, max}`
/// of numbers. Throws through the Value.
Bounds read(Value& value, const Spec& spec);

}  // namespace ftforce::limits
