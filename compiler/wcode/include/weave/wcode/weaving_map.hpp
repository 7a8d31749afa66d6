// The weaving map W (paper Sec. 4.2): (N+1) x (M+1) green/magenta/blue cells, built from K by Steps 1-5.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "weave/wcode/knit_map.hpp"

namespace weave::wcode {

/// One cell of W: what warp j does while weaving row i.
enum class Weave : char {
  green = 'g',    ///< released one stitch height, jacquard down
  magenta = 'm',  ///< released one stitch height, jacquard up (lifted)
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
        shuttle_(static_cast<std::size_t>(rows), 0),
        stitches_(static_cast<std::size_t>(rows), 0) {}

  int rows() const { return rows_; }  ///< N + 1
  int cols() const { return cols_; }  ///< M + 1 (warps)
  Weave at(int row, int col) const { return cells_[index(row, col)]; }
  void set(int row, int col, Weave w) { cells_[index(row, col)] = w; }
  int shuttle(int row) const { return shuttle_[static_cast<std::size_t>(row - 1)]; }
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

}  // namespace weave::wcode
