// ftforce/number.hpp — the one reader of decimal numbers for scenario files and the command
// line, so that both accept and refuse exactly the same text.
// Room: I/O layer (setup).
#pragma once

#include <string>
#include <string_view>

namespace ftforce {

/// What read_number made of a text.
struct NumberText {
  bool ok = false;
  double value = 0.0;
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
/// check (limits may be infinite).
[[nodiscard]] NumberText read_number(std::string_view text);

}  // namespace ftforce
