// src/text.hpp — private to the library: how user-given names are quoted in error messages,
// for the parsers (scenario.cpp, urdf.cpp). Every message is one line, whatever the file's
// names contain.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace ftforce::detail {

/// `text` with control characters escaped (newline as \n, others as \xNN): names come from
/// the user's files (a quoted YAML key "a\nb", a URDF link `a&#10;b`).
inline std::string printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      char escape[5];
      std::snprintf(escape, sizeof escape, "\\x%02x", byte);
      out += escape;
    }
  }
  return out;
}

/// Longest text echoed back whole: a longer one (a 5 MB robot name) is cut.
inline constexpr std::size_t kEchoLimit = 80;

/// `text` cut to kEchoLimit bytes (never inside a UTF-8 character) with "..." appended,
/// or `text` itself when it is short enough.
inline std::string shortened(const std::string& text) {
  if (text.size() <= kEchoLimit) return text;
  std::size_t cut = kEchoLimit;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "...";
}

/// 'text', escaped, cut to kEchoLimit bytes ("'abc...' (5242880 bytes)" when cut). Built by
/// append: GCC 12 warns (-Wrestrict, a false positive) on "'" + printable(...).
inline std::string in_quotes(const std::string& text) {
  std::string out = "'";
  out += printable(shortened(text));
  out += '\'';
  if (text.size() > kEchoLimit) {
    out += " (";
    out += std::to_string(text.size());
    out += " bytes)";
  }
  return out;
}

}  // namespace ftforce::detail
