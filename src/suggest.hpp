// src/suggest.hpp — private to the library: "did you mean" for every parser (scenario files,
// URDF link names). One edit distance for the project, so that a typo is judged the same
// way wherever a name is looked up.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

// Hidden from libftforce.so's exports (cmake/ftforce.map exports all of namespace ftforce):
// private helpers are no part of the API (tests/consumer.cmake checks for ftforce::detail).
#ifndef FTFORCE_PRIVATE
#define FTFORCE_PRIVATE __attribute__((visibility("hidden")))
#endif

namespace ftforce::detail {

/// Edit distance (optimal string alignment: insertions, deletions, substitutions and
/// transpositions of neighbours count 1), case-insensitive.
[[nodiscard]] FTFORCE_PRIVATE std::size_t edit_distance(const std::string& a, const std::string& b);

/// The closest candidate when it is close enough to be a plausible typo of `word` (one edit
/// for short words, a third of the length for long ones; or a word that begins with a
/// candidate, or the start of one: "degrees" for "deg"), else empty. Ties go to the first
/// candidate. Words longer than kEchoLimit are no typo (and would take seconds).
[[nodiscard]] FTFORCE_PRIVATE std::string nearest(const std::string& word, const std::vector<std::string>& candidates);

/// `items` joined by `separator`.
[[nodiscard]] FTFORCE_PRIVATE std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

/// "(did you mean 'x'?)" when a candidate is near, else "(<list_label>: a, b, c)".
[[nodiscard]] FTFORCE_PRIVATE std::string choices_hint(const std::string& word, const std::vector<std::string>& candidates,
                                       const std::string& list_label = "one of");

}  // namespace ftforce::detail
