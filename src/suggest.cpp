// suggest.cpp — see suggest.hpp.
#include "suggest.hpp"

#include "text.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace ftforce::detail {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  const auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same(a[i - 1], b[j - 1]) ? 0u : 1u)});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > kEchoLimit) return {};
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  const std::size_t close = std::max<std::size_t>(1, std::min(word.size(), best.size()) / 3);
  if (best_distance <= close && best_distance < word.size()) return best;
  for (const std::string& c : candidates) {
    const std::size_t n = std::min(word.size(), c.size());
    if (n >= 3 && edit_distance(word.substr(0, n), c.substr(0, n)) == 0) return c;
  }
  return {};
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string choices_hint(const std::string& word, const std::vector<std::string>& candidates,
                         const std::string& list_label) {
  const std::string near = nearest(word, candidates);
  if (!near.empty()) return "(did you mean " + in_quotes(near) + "?)";
  return "(" + list_label + ": " + join(candidates) + ")";
}

}  // namespace ftforce::detail
