// src/csv_fields.hpp — private to the library: the fields of a CSV line (pose paths, IK
// targets), cut and read the same way by every reader of the project's CSV inputs.
// Room: parsing helpers; no I/O, no state.
#pragma once

#include "ftforce/number.hpp"
#include "text.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce::detail {

/// `text` without its leading and trailing blanks, tabs and carriage returns.
inline std::string trim_field(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

/// The fields between `separator`s, empty ones kept ("a,,b" gives three).
inline std::vector<std::string> split_fields(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

/// A finite number by the scenario files' reader (ftforce/number.hpp), else
/// std::invalid_argument "<where> '<token>' <problem>" (or "<where> is empty").
inline double finite_field(const std::string& raw, const std::string& where) {
  const std::string token = trim_field(raw);
  if (token.empty()) throw std::invalid_argument(where + " is empty");
  const NumberText read = read_number(token);
  if (!read.ok) throw std::invalid_argument(where + " " + in_quotes(token) + " " + read.problem);
  if (!std::isfinite(read.value)) throw std::invalid_argument(where + " " + in_quotes(token) + " is not a finite number");
  return read.value;
}

}  // namespace ftforce::detail
