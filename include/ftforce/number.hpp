// ftforce/number.hpp — the one reader of decimal numbers for scenario files and the command
// line, so that both accept and refuse exactly the same text; and the checks and the echo
// of a number that every front end's messages share (scenario files, Python).
// Room: I/O layer (setup).
#pragma once

#include <string>
#include <string_view>

namespace ftforce {

/// Why read_number refused a text (the kind to branch on; `problem` is its message).
enum class NumberError {
  None,        ///< read
  NotANumber,  ///< not the text of a number
  OutOfRange,  ///< beyond the range of a double
  TooSmall,    ///< nonzero, but would round to zero
};

/// What read_number made of a text.
struct NumberText {
  bool ok = false;
  double value = 0.0;
  NumberError error = NumberError::None;
  /// When !ok, the problem after the quoted text, e.g. "is not a number", "is out of range
  /// (larger in magnitude than 1.8e308)", "is too small in magnitude for a double (below
  /// 4.9e-324; write 0 for zero)".
  std::string problem;
};

/// Reads the whole of `text` as one number: an optional sign (`+` or `-`), digits with an
/// optional point and an optional exponent (`25`, `-1.5e-3`, `.5`, `+3`); or YAML's
/// infinities and NaN (`.inf`, `+.inf`, `-.inf`, `.Inf`, `.INF`, `.nan`, `.NaN`, `.NAN`).
/// No spaces, no hexadecimal, no words (`inf`, `nan` are not numbers). A value beyond the
/// range of a double is refused, and so is a nonzero value that would round to zero (it
/// would be silently changed); subnormal values are kept. Finite-ness is the caller's
/// check (limits may be infinite): finite_problem.
[[nodiscard]] NumberText read_number(std::string_view text);

/// Which infinity a value may be where it is read: none, +inf (an upper bound or a
/// symmetric limit: "no bound"), or -inf (a lower bound).
enum class AllowedInfinity { None, Positive, Negative };

/// A number as messages echo it: up to 10 significant digits; `.nan`, `.inf`, `-.inf` as
/// YAML writes them; never "-0".
[[nodiscard]] std::string echo_number(double value);

/// Empty when `value` may stand where `allowed` says, else the problem: "must be a number,
/// got .nan", "must be a finite number, got .inf", "... got -.inf (only .inf, for no bound,
/// is allowed here)".
[[nodiscard]] std::string finite_problem(double value, AllowedInfinity allowed);

}  // namespace ftforce
