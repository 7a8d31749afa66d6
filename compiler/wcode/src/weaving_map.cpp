// Sec. 4.2 Steps 1-5, one loop per step so the code can be read against the paper.
#include "weave/wcode/weaving_map.hpp"

#include <algorithm>

#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/knit_rules.hpp"

namespace weave::wcode {
namespace {

/// Shuttle directions and stitch counts per weaving row (row i+1 weaves knitting row i), and
/// the checks both builders end with.
void finish_rows(const KnitMap& k, WeavingMap& w) {
  const int n = k.rows(), m = k.cols();
  for (int i = 1; i <= n; ++i) {
    int count = 0;
    Cell dir = Cell::white;
    for (int j = 1; j <= m; ++j)
      if (is_stitch(k.at(i, j))) {
        ++count;
        dir = k.at(i, j);
      }
    w.set_shuttle(i + 1, dir == Cell::ltr ? 0 : 1);
    w.set_stitches(i + 1, count);
  }
  w.set_shuttle(1, 1 - w.shuttle(2));
  w.set_stitches(1, w.stitches(2));

  for (int i = 1; i <= n + 1; ++i) {
    if (i > 1) WEAVE_ASSERT(w.shuttle(i) != w.shuttle(i - 1), "weaving rows alternate direction");
    for (int j = 1; j <= m + 1; ++j)
      WEAVE_ASSERT(!(w.at(i, j) == Weave::magenta && i % 2 == j % 2), "Step 5 leaves no magenta at equal parity");
  }
}

}  // namespace

WeavingMap build_weaving_map(const KnitMap& k) {
  WEAVE_ASSERT(check_knit(k, 1).ok(), "build_weaving_map needs a knitting map that passes check_knit");
  const int n = k.rows();
  const int m = k.cols();

  // Step 1.
  WeavingMap w(n + 1, m + 1);

  // Step 2.
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= m; ++j) {
      if (is_stitch(k.at(i, j)))
        w.set(i + 1, j, Weave::magenta);
      else if (k.at(i, j) == Cell::gray)
        w.set(i + 1, j, Weave::blue);
    }

  // Step 3. After Step 2 only columns 1..M of rows 2..N+1 can be non-green, so j'+1 <= M+1.
  for (int i = 2; i <= n + 1; ++i) {
    int last = 0;
    for (int j = 1; j <= m + 1; ++j)
      if (w.at(i, j) != Weave::green) last = j;
    WEAVE_ASSERT(last >= 1 && last <= m, "a valid knitting row has a stitch, so its weaving row a non-green cell");
    w.set(i, last + 1, w.at(i, last));
  }

  // Step 4.
  for (int j = 1; j <= m + 1; ++j) w.set(1, j, w.at(2, j));

  // Step 5: parity on W's own row and column numbers.
  for (int i = 1; i <= n + 1; ++i)
    for (int j = 1; j <= m + 1; ++j)
      if (w.at(i, j) == Weave::magenta && i % 2 == j % 2) w.set(i, j, Weave::green);

  finish_rows(k, w);
  return w;
}

WeavingMap build_weaving_map(const KnitMap& k, const WarpUsage& usage) {
  WEAVE_ASSERT(check_knit(k, 1).ok(), "build_weaving_map needs a knitting map that passes check_knit");
  const int n = k.rows();
  const int m = k.cols();
  WEAVE_ASSERT(usage.rows() == n && usage.warps() == m + 1, "the warp usage must be N x (M+1)");
  WeavingMap w(n + 1, m + 1);
  auto state = [](int row, int warp, bool used) {
    if (!used) return Weave::blue;
    return row % 2 == warp % 2 ? Weave::green : Weave::magenta;
  };
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= m + 1; ++j) w.set(i + 1, j, state(i + 1, j, usage.used(i, j)));
  for (int j = 1; j <= m + 1; ++j) w.set(1, j, state(1, j, usage.used(1, j)));
  finish_rows(k, w);
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= m + 1; ++j)
      WEAVE_ASSERT((w.at(i + 1, j) != Weave::blue) == usage.used(i, j), "a warp is released exactly where it is used");
  return w;
}

std::vector<RowTurns> released_span(const WeavingMap& w) {
  std::vector<RowTurns> out(static_cast<std::size_t>(w.rows()));
  for (int i = 1; i <= w.rows(); ++i) {
    RowTurns& t = out[static_cast<std::size_t>(i - 1)];
    for (int j = 1; j <= w.cols(); ++j)
      if (w.at(i, j) != Weave::blue) {
        if (!t.first) t.first = j;
        t.last = j;
      }
  }
  return out;
}

std::vector<int> woven_stitches(const WeavingMap& w) {
  std::vector<int> out(static_cast<std::size_t>(w.cols()), 0);
  for (int i = 2; i <= w.rows(); ++i)
    for (int j = 1; j <= w.cols(); ++j)
      out[static_cast<std::size_t>(j - 1)] += w.releases(i, j);
  return out;
}

void WeavingMap::set_releases(int row, int col, int n) {
  WEAVE_ASSERT(at(row, col) != Weave::blue, "a held (blue) cell releases nothing");
  WEAVE_ASSERT(n >= 1 && n <= kMaxReleasesPerRow, "a cell releases 1 to kMaxReleasesPerRow stitch heights a row");
  extra_[index(row, col)] = static_cast<std::uint8_t>(n - 1);
}

int WeavingMap::row_releases(int row) const {
  int most = 0;
  for (int j = 1; j <= cols_; ++j) most = std::max(most, releases(row, j));
  return most;
}

}  // namespace weave::wcode
