// "Did you mean ...?" for misspelt keys and values: the closest candidate by edit distance.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hysim::scenarios {

//! Optimal-string-alignment distance (Levenshtein plus adjacent transpositions), case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);

//! The candidate nearest to `word` if it is close enough to be a likely typo: distance at most
//! max(1, |word| / 3), or one is a prefix of the other (3+ characters); ties go to the first candidate.
std::optional<std::string> did_you_mean(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace hysim::scenarios
