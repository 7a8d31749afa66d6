// Test helper: random VALID knitting maps (short rows, alternating, rule 4 kept, gray/white consistent).
#pragma once

#include <algorithm>
#include <random>

#include "weave/wcode/knit_map.hpp"

namespace weave::test {

/// A random valid map of rows x cols. Rows are built bottom up: each row is one run
/// of stitches whose first stitch is within one column of the previous row's last
/// stitch (rule 4), directions alternate (rule 3); then every column's non-stitch cells
/// between its first and last stitch become gray and all others white (the white/gray
/// rule). `short_bias` in [0,1] makes runs shorter (more short rows, more gray).
inline wcode::KnitMap random_valid_map(std::mt19937& rng, int rows, int cols, double short_bias = 0.5) {
  using wcode::Cell;
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  std::bernoulli_distribution shorten(short_bias);
  wcode::KnitMap k(rows, cols);
  Cell dir = uniform(0, 1) ? Cell::ltr : Cell::rtl;
  int lo = uniform(1, cols), hi = uniform(lo, cols);
  for (int i = 1; i <= rows; ++i) {
    if (i > 1) {
      // Where the previous row ended; this row starts next to it and runs the other way.
      int end = dir == Cell::ltr ? hi : lo;
      dir = dir == Cell::ltr ? Cell::rtl : Cell::ltr;
      int start = std::clamp(end + uniform(-1, 1), 1, cols);
      if (dir == Cell::rtl) {  // starts at its right end
        hi = start;
        lo = shorten(rng) ? uniform(std::max(1, hi - cols / 3), hi) : uniform(1, hi);
      } else {  // starts at its left end
        lo = start;
        hi = shorten(rng) ? uniform(lo, std::min(cols, lo + cols / 3)) : uniform(lo, cols);
      }
    }
    for (int j = lo; j <= hi; ++j) k.set(i, j, dir);
  }
  for (int j = 1; j <= cols; ++j) {
    int first = 0, last = 0;
    for (int i = 1; i <= rows; ++i)
      if (wcode::is_stitch(k.at(i, j))) {
        if (!first) first = i;
        last = i;
      }
    for (int i = first + 1; first && i < last; ++i)
      if (!wcode::is_stitch(k.at(i, j))) k.set(i, j, Cell::gray);
  }
  return k;
}

}  // namespace weave::test
