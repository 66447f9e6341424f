// number.cpp — see ftforce/number.hpp.
#include "ftforce/number.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace ftforce {

NumberText read_number(std::string_view text) {
  NumberText out;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (text == ".inf" || text == ".Inf" || text == ".INF" || text == "+.inf" || text == "+.Inf" || text == "+.INF") {
    out.ok = true;
    out.value = kInf;
    return out;
  }
  if (text == "-.inf" || text == "-.Inf" || text == "-.INF") {
    out.ok = true;
    out.value = -kInf;
    return out;
  }
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    out.ok = true;
    out.value = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.problem = "is not a number";
  std::string_view body = text;
  // from_chars takes '-' but not '+'; accept both as users write them.
  if (!body.empty() && body.front() == '+') {
    body.remove_prefix(1);
    if (!body.empty() && body.front() == '-') return out;  // "+-5"
  }
  const std::string_view digits = !body.empty() && body.front() == '-' ? body.substr(1) : body;
  // A digit or a point must come first: from_chars would also read the words inf and nan.
  if (digits.empty() || !(std::isdigit(static_cast<unsigned char>(digits.front())) || digits.front() == '.')) {
    return out;
  }
  double value = 0.0;
  const char* end = body.data() + body.size();
  const auto [ptr, ec] = std::from_chars(body.data(), end, value, std::chars_format::general);
  if (ptr != end) return out;
  if (ec == std::errc::result_out_of_range) {
    // Beyond the range, or so small that it rounds to zero: strtod tells which.
    const std::string copy(body);
    const double rounded = std::strtod(copy.c_str(), nullptr);
    out.problem = std::isinf(rounded) ? "is out of range (larger in magnitude than 1.8e308)"
                                      : "is too small in magnitude for a double (below 4.9e-324; write 0 for zero)";
    return out;
  }
  if (ec != std::errc()) return out;
  out.ok = true;
  out.value = value;
  out.problem.clear();
  return out;
}

}  // namespace ftforce
