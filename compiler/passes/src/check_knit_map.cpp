// Internal knitting-map rule check used as the knitmap pass's postcondition.
#include "check_knit_map.hpp"

#include <cstdlib>

#include <fmt/format.h>

namespace weave::compiler::detail {

std::string knit_map_violation(const wcode::KnitMap& K) {
  using wcode::Cell;
  const int N = K.rows(), M = K.cols();
  if (N < 1 || M < 1) return "the map is empty";
  std::vector<int> first(static_cast<std::size_t>(N) + 1), last(static_cast<std::size_t>(N) + 1);
  std::vector<Cell> dir(static_cast<std::size_t>(N) + 1);
  for (int i = 1; i <= N; ++i) {
    int f = 0, l = 0;
    Cell d = Cell::white;
    for (int j = 1; j <= M; ++j) {
      const Cell c = K.at(i, j);
      if (!wcode::is_stitch(c)) continue;
      if (f == 0) {
        f = j;
        d = c;
      } else if (c != d) {
        return fmt::format("rule 1: row {} mixes directions (column {})", i, j);
      } else if (l != j - 1) {
        return fmt::format("rule 2: row {} has a gap before column {}", i, j);
      }
      l = j;
    }
    if (f == 0) return fmt::format("rule 1: row {} has no stitch", i);
    first[static_cast<std::size_t>(i)] = f;
    last[static_cast<std::size_t>(i)] = l;
    dir[static_cast<std::size_t>(i)] = d;
    if (i > 1 && d == dir[static_cast<std::size_t>(i) - 1])
      return fmt::format("rule 3: rows {} and {} run the same way", i - 1, i);
  }
  for (int i = 1; i < N; ++i) {
    const bool ltr = dir[static_cast<std::size_t>(i)] == Cell::ltr;
    const int end = ltr ? last[static_cast<std::size_t>(i)] : first[static_cast<std::size_t>(i)];
    const int next = ltr ? last[static_cast<std::size_t>(i) + 1] : first[static_cast<std::size_t>(i) + 1];
    if (std::abs(end - next) > 1)
      return fmt::format("rule 4: row {} ends in column {} but row {} starts in column {}", i, end, i + 1, next);
  }
  for (int j = 1; j <= M; ++j) {
    int lo = 0, hi = 0;
    for (int i = 1; i <= N; ++i)
      if (wcode::is_stitch(K.at(i, j))) {
        if (lo == 0) lo = i;
        hi = i;
      }
    for (int i = 1; i <= N; ++i) {
      const Cell c = K.at(i, j);
      const bool inside = lo != 0 && i >= lo && i <= hi;
      if (inside && c == Cell::white)
        return fmt::format("white/gray: row {} column {} is white between the column's stitches", i, j);
      if (!inside && c != Cell::white)
        return fmt::format("white/gray: row {} column {} must be white outside the column's stitches", i, j);
    }
  }
  return {};
}

}  // namespace weave::compiler::detail
