// Edit distance (optimal string alignment) and the "did you mean" choice.
#include "weave/diag/suggest.hpp"

#include <algorithm>

namespace weave::diag {

int edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  if (n > 256 || m > 256) return static_cast<int>(std::max(n, m));
  // Three rows of the table: the transposition looks two rows back.
  std::vector<int> rows(3 * (m + 1), 0);
  int* before = rows.data();
  int* prev = before + (m + 1);
  int* cur = prev + (m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], before[j - 2] + 1);
    }
    std::swap(before, prev);  // the rows move up: before <- prev <- cur
    std::swap(prev, cur);
  }
  return prev[m];
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const int limit = std::max(1, static_cast<int>(word.size()) / 3);
  std::string best;
  int best_d = limit + 1;
  auto lower = [](char ch) { return ch >= 'A' && ch <= 'Z' ? static_cast<char>(ch - 'A' + 'a') : ch; };
  auto same_but_case = [&](const std::string& c) {
    return c.size() == word.size() &&
           std::equal(c.begin(), c.end(), word.begin(), [&](char x, char y) { return lower(x) == lower(y); });
  };
  // The same word in another case (`STEP` for `step`) is the nearest of all.
  for (const auto& c : candidates)
    if (c != word && same_but_case(c)) return c;
  for (const auto& c : candidates) {
    if (c == word) continue;
    // The distance is at least the difference in length: such a candidate cannot be nearer.
    const std::size_t gap = c.size() > word.size() ? c.size() - word.size() : word.size() - c.size();
    if (gap >= static_cast<std::size_t>(best_d)) continue;
    const int dist = edit_distance(word, c);
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  return best;
}

}  // namespace weave::diag
