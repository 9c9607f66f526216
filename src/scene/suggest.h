#pragma once
// "Did you mean ...?" for misspelt keys, enum values and names.

#include <string>
#include <string_view>
#include <vector>

namespace ct {

/// Optimal-string-alignment distance: insertions, deletions, substitutions and
/// transpositions of adjacent characters each cost 1.
std::size_t editDistance(std::string_view a, std::string_view b);

/// The candidate closest to `word` if it is a plausible misspelling (distance at
/// most 1 for short words, 2 from 5 characters, or equal ignoring case); else "".
std::string closestMatch(std::string_view word, const std::vector<std::string>& candidates);

/// "; did you mean `radius`?" or "" when nothing is close.
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

/// "`a`, `b` or `c`": a list for messages.
std::string quotedList(const std::vector<std::string>& items,
                       std::string_view lastSeparator = " or ");

}  // namespace ct
