// number.cpp — see ftforce/number.hpp.
#include "ftforce/number.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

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
  out.error = NumberError::NotANumber;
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
    out.error = std::isinf(rounded) ? NumberError::OutOfRange : NumberError::TooSmall;
    out.problem = std::isinf(rounded) ? "is out of range (larger in magnitude than 1.8e308)"
                                      : "is too small in magnitude for a double (below 4.9e-324; write 0 for zero)";
    return out;
  }
  if (ec != std::errc()) return out;
  out.ok = true;
  out.value = value;
  out.error = NumberError::None;
  out.problem.clear();
  return out;
}

std::string echo_number(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (value == 0.0) value = 0.0;  // no "-0"
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

std::string finite_problem(double value, AllowedInfinity allowed) {
  if (std::isnan(value)) return "must be a number, got .nan";
  if (!std::isinf(value)) return {};
  if (allowed == AllowedInfinity::Positive && value > 0) return {};
  if (allowed == AllowedInfinity::Negative && value < 0) return {};
  std::string only;
  if (allowed == AllowedInfinity::Positive) only = " (only .inf, for no bound, is allowed here)";
  if (allowed == AllowedInfinity::Negative) only = " (only -.inf, for no bound, is allowed here)";
  return "must be a finite number, got " + echo_number(value) + only;
}

}  // namespace ftforce
