#include "scene/suggest.h"

#include <algorithm>
#include <cctype>

namespace ct {

std::size_t editDistance(std::string_view a, std::string_view b) {
  // Dynamic programme over prefixes; d[i][j] is the distance of a[0..i) and b[0..j).
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

}  // namespace

std::string closestMatch(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string w = lower(word);
  // Short words tolerate one edit, longer ones two; more would suggest unrelated keys.
  const std::size_t limit = w.size() < 5 ? 1 : 2;
  std::string best;
  std::size_t bestDistance = limit + 1;
  for (const std::string& c : candidates) {
    const std::size_t dist = editDistance(w, lower(c));
    if (dist < bestDistance && dist < std::max<std::size_t>(c.size(), 1)) {
      best = c;
      bestDistance = dist;
    }
  }
  return best;
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string match = closestMatch(word, candidates);
  return match.empty() ? std::string() : "; did you mean `" + match + "`?";
}

std::string quotedList(const std::vector<std::string>& items, std::string_view lastSeparator) {
  std::string r;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) r += (i + 1 == items.size()) ? std::string(lastSeparator) : std::string(", ");
    r += "`" + items[i] + "`";
  }
  return r;
}

}  // namespace ct
