// The weaving map W (paper Sec. 4.2): (N+1) x (M+1) green/magenta/blue cells, built from K by Steps 1-5.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "weave/wcode/isa.hpp"
#include "weave/wcode/knit_map.hpp"
#include "weave/wcode/warp_usage.hpp"

namespace weave::wcode {

/// One cell of W: what warp j does while weaving row i.
enum class Weave : char {
  green = 'g',    ///< released (one stitch height, or WeavingMap::releases of them), jacquard down
  magenta = 'm',  ///< released (one stitch height, or WeavingMap::releases of them), jacquard up (lifted)
  blue = 'b',     ///< held by its beam (not released), jacquard down
};

/// W with 1-based indices: row 1 is woven first, column j is warp j. Each row also
/// carries its shuttle direction (0 = left to right, 1 = right to left) and the number
/// of stitches of the knitting row it weaves (row 1, which has no knitting row, copies row 2).
class WeavingMap {
public:
  WeavingMap() = default;
  WeavingMap(int rows, int cols)
      : rows_(rows),
        cols_(cols),
        cells_(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), Weave::green),
        extra_(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0),
        shuttle_(static_cast<std::size_t>(rows), 0),
        stitches_(static_cast<std::size_t>(rows), 0) {}

  int rows() const { return rows_; }  ///< N + 1
  int cols() const { return cols_; }  ///< M + 1 (warps)
  Weave at(int row, int col) const { return cells_[index(row, col)]; }
  /// Sets the cell's colour. Blue (held) releases nothing, so it drops any extra releases.
  void set(int row, int col, Weave w) {
    cells_[index(row, col)] = w;
    if (w == Weave::blue) extra_[index(row, col)] = 0;
  }
  /// Stitch heights warp `col` pays out in row `row`: 0 when blue (held), else 1 unless
  /// set_releases gave more (a float that must bridge a gap longer than its rows, paper
  /// Sec. 4.2's green/magenta release "a length s_h", repeated: one C line per s_h).
  int releases(int row, int col) const {
    return at(row, col) == Weave::blue ? 0 : 1 + extra_[index(row, col)];
  }
  /// Precondition: the cell is not blue and 1 <= n <= kMaxReleasesPerRow (InternalError otherwise).
  void set_releases(int row, int col, int n);
  /// The most releases of any cell of row `row` (0 when the row holds every warp): its C lines.
  int row_releases(int row) const;  int shuttle(int row) const { return shuttle_[static_cast<std::size_t>(row - 1)]; }
  void set_shuttle(int row, int dir) { shuttle_[static_cast<std::size_t>(row - 1)] = dir; }
  int stitches(int row) const { return stitches_[static_cast<std::size_t>(row - 1)]; }
  void set_stitches(int row, int n) { stitches_[static_cast<std::size_t>(row - 1)] = n; }
  bool operator==(const WeavingMap&) const = default;

private:
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row - 1) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(col - 1);
  }
  int rows_ = 0;
  int cols_ = 0;
  std::vector<Weave> cells_;
  std::vector<std::uint8_t> extra_;  ///< per cell, releases beyond the first (0 for blue)
  std::vector<int> shuttle_;
  std::vector<int> stitches_;
};

/// Builds W from K exactly as Sec. 4.2 writes it (1-based i, j):
///  1. W is (N+1) x (M+1), all green.
///  2. K(i,j) stitch -> W(i+1,j) magenta; K(i,j) gray -> W(i+1,j) blue.
///  3. every row i != 1: if the last (rightmost) non-green cell is W(i,j'), W(i,j'+1) = W(i,j').
///  4. W(1,j) = W(2,j) for every j.
///  5. magenta W(i,j) with i, j both odd or both even -> green.
/// Shuttle: row i+1 runs as knitting row i ('>' -> 0, '<' -> 1); row 1 opposite to row 2.
/// Precondition: check_knit(k).ok() (an invalid map is a bug in the caller: InternalError).
/// Postconditions (checked): sizes, alternating shuttle, no magenta at equal parity. O(N*M).
WeavingMap build_weaving_map(const KnitMap& k);

/// Builds W from K and the stitch mesh's warp usage U (what `weave compile` does for a surface):
/// warp j is released in weaving row i+1 exactly when U(i, j) (a kept stitch of knitting row i
/// has warp j as a side), and held (blue) otherwise; a released warp is lifted (magenta) when
/// i+1 and j differ in parity, else down (green), as Step 5 leaves it. So a warp that is only
/// a turn's apex, or lies in a hole inside a column's gray span, or outside the piece, is held:
/// each warp is released once per stitch it bounds, which is what makes it its isocurve's length.
/// Row 1 (the set-up shed) releases what row 2 does, with its own parity (Step 4, then Step 5).
/// Shuttle and stitch counts per row come from K as in build_weaving_map(K).
/// Preconditions: check_knit(k).ok(), U is N x (M+1). Postconditions (checked): W(i+1, j) is
/// non-blue iff U(i, j), alternating shuttle, no magenta at equal parity. O(N*M).
WeavingMap build_weaving_map(const KnitMap& k, const WarpUsage& usage);

/// Where a weaving row's weft turns: the warps at its two turning points (1-based, first <= last),
/// which the robot arms pull (`@row first= last=`); {0, 0} for a row that releases no warp.
struct RowTurns {
  int first = 0;
  int last = 0;
  bool operator==(const RowTurns&) const = default;
};

/// Per weaving row i at [i-1]: its first and last non-blue (released) warp. On a map from
/// build_weaving_map(K, U), before any float is released, that is the row's woven span. O(N*M).
std::vector<RowTurns> released_span(const WeavingMap& w);

/// Releases of warp j (1..M+1) in weaving rows 2..N+1 at [j-1]: the stitch heights W pays out on it
/// (row 1 is the set-up shed), WeavingMap::releases summed. For a map from build_weaving_map(K, U)
/// this is U's count (every cell releases at most one).
std::vector<int> woven_stitches(const WeavingMap& w);

}  // namespace weave::wcode
