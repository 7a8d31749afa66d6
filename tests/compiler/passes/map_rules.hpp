// Test helper: an independent check of the knitting-map rules and the column stitch bounds.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "weave/wcode/knit_map.hpp"

namespace weave::test {

/// Empty when K keeps rules 1-4 and the white/gray rule; else what is wrong.
inline std::string map_problem(const wcode::KnitMap& K) {
  using wcode::Cell;
  if (K.rows() == 0 || K.cols() == 0) return "empty map";
  std::vector<int> lo(static_cast<std::size_t>(K.rows()) + 1), hi(lo.size());
  std::vector<Cell> d(lo.size());
  for (int i = 1; i <= K.rows(); ++i) {
    std::string cells;
    for (int j = 1; j <= K.cols(); ++j) cells.push_back(static_cast<char>(K.at(i, j)));
    const auto a = cells.find_first_of("<>"), b = cells.find_last_of("<>");
    if (a == std::string::npos) return "row " + std::to_string(i) + " has no stitch";
    for (auto x = a; x <= b; ++x)
      if (cells[x] != cells[a]) return "row " + std::to_string(i) + " not one contiguous run of one direction";
    lo[static_cast<std::size_t>(i)] = static_cast<int>(a) + 1;
    hi[static_cast<std::size_t>(i)] = static_cast<int>(b) + 1;
    d[static_cast<std::size_t>(i)] = static_cast<Cell>(cells[a]);
  }
  for (int i = 1; i < K.rows(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (d[u] == d[u + 1]) return "rows " + std::to_string(i) + "," + std::to_string(i + 1) + " same direction";
    const int end = d[u] == Cell::ltr ? hi[u] : lo[u];
    const int start = d[u + 1] == Cell::ltr ? lo[u + 1] : hi[u + 1];
    if (std::abs(end - start) > 1) return "rule 4 broken after row " + std::to_string(i);
  }
  for (int j = 1; j <= K.cols(); ++j) {
    int a = 0, b = 0;
    for (int i = 1; i <= K.rows(); ++i)
      if (wcode::is_stitch(K.at(i, j))) b = i, a = a ? a : i;
    for (int i = 1; i <= K.rows(); ++i) {
      const bool in = a && i >= a && i <= b;
      if (in == (K.at(i, j) == Cell::white)) return "white/gray wrong at row " + std::to_string(i) + " column " + std::to_string(j);
    }
  }
  return {};
}

inline int column_stitches(const wcode::KnitMap& K, int j) {
  int n = 0;
  for (int i = 1; i <= K.rows(); ++i) n += wcode::is_stitch(K.at(i, j)) ? 1 : 0;
  return n;
}

/// Worst excess, in stitches, of a column's count beyond [min, max] of its warps' lengths / s_h,
/// less the allowance max(2, 3 %); <= 0 when every column is within.
inline double worst_column_excess(const wcode::KnitMap& K, const std::vector<double>& L, double s_h) {
  double worst = -1e9;
  for (int j = 1; j <= K.cols(); ++j) {
    const double a = L[static_cast<std::size_t>(j) - 1] / s_h, b = L[static_cast<std::size_t>(j)] / s_h;
    const double lo = std::min(a, b), hi = std::max(a, b), n = column_stitches(K, j);
    worst = std::max(worst, std::max(lo - n, n - hi) - std::max(2.0, 0.03 * hi));
  }
  return worst;
}

}  // namespace weave::test
