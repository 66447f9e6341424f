// src/text.hpp — private to the project (the library's parsers and the sweep's options, the
// CLI): how user-given names and values are quoted in error messages. Every message is one
// line, whatever the files and the command line contain.
#pragma once

#include <algorithm>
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

/// 'text', escaped, then cut to kEchoLimit characters as shown ("'abc...' (5242880 bytes)" when
/// cut: the size is the text's own), never inside an escape or a UTF-8 character, so that a
/// line of ESC bytes is as short on the terminal as a line of letters. Built by append: GCC 12
/// warns (-Wrestrict, a false positive) on "'" + printable(...).
inline std::string in_quotes(const std::string& text) {
  // Each byte shows as at least one character: the first kEchoLimit + 1 bytes decide the cut.
  std::string shown = printable(text.substr(0, kEchoLimit + 1));
  const bool cut = shown.size() > kEchoLimit || text.size() > kEchoLimit + 1;
  if (cut) {
    std::size_t at = std::min(kEchoLimit, shown.size());
    while (at > 0 && (static_cast<unsigned char>(shown[at]) & 0xC0) == 0x80) --at;
    const std::size_t escape = shown.rfind('\\', at == 0 ? 0 : at - 1);
    if (escape != std::string::npos && at - escape < 4) at = escape;  // "\x1b" stays whole
    shown.resize(at);
    shown += "...";
  }
  std::string out = "'";
  out += shown;
  out += '\'';
  if (cut) {
    out += " (";
    out += std::to_string(text.size());
    out += " bytes)";
  }
  return out;
}

}  // namespace ftforce::detail
