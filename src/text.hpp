// src/text.hpp — private to the library: how user-given names are quoted in error messages,
// for the parsers (scenario.cpp, urdf.cpp). Every message is one line, whatever the file's
// names contain.
#pragma once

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

/// 'text', escaped. Built by append: GCC 12 warns (-Wrestrict, a false positive) on
/// "'" + printable(...).
inline std::string in_quotes(const std::string& text) {
  std::string out = "'";
  out += printable(text);
  out += '\'';
  return out;
}

}  // namespace ftforce::detail
