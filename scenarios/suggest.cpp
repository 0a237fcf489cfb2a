#include "scenarios/suggest.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

namespace hysim::scenarios {

namespace {
char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }
}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rolling rows of the dynamic programme: d[i][j] = distance of a[0..i) and b[0..j).
  const std::size_t n = b.size();
  std::vector<std::size_t> prev2(n + 1), prev(n + 1), cur(n + 1);
  for (std::size_t j = 0; j <= n; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);
    }
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[n];
}

std::optional<std::string> did_you_mean(std::string_view word, std::span<const std::string_view> candidates) {
  const std::size_t limit = std::max<std::size_t>(1, word.size() / 3);
  std::optional<std::string> best;
  std::size_t best_distance = limit + 1;
  for (const auto candidate : candidates) {
    std::size_t d = edit_distance(word, candidate);
    // A correct prefix ("stalk" for "stalk_width_mm") counts as close.
    if (word.size() >= 3 && candidate.size() > word.size() &&
        edit_distance(word, candidate.substr(0, word.size())) == 0)
      d = std::min(d, limit);
    // ... and so does a known key with more appended ("maximum" for "max").
    if (candidate.size() >= 3 && word.size() > candidate.size() &&
        edit_distance(candidate, word.substr(0, candidate.size())) == 0)
      d = std::min(d, limit);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(candidate);
    }
  }
  return best;
}

}  // namespace hysim::scenarios
