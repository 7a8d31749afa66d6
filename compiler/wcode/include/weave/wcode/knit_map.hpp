// The knitting map K (paper Sec. 4.1): N rows x M columns of white/gray/stitch cells.
#pragma once

#include <cstdint>
#include <vector>

namespace weave::wcode {

/// One cell of K. The characters are the `.knit` text format's.
enum class Cell : char {
  white = '.',  ///< no stitch, outside the piece
  gray = '#',   ///< no stitch, warp held (short row)
  ltr = '>',    ///< a stitch made left to right (yellow)
  rtl = '<',    ///< a stitch made right to left (cyan)
};

constexpr bool is_stitch(Cell c) { return c == Cell::ltr || c == Cell::rtl; }

/// K with 1-based indices as in the paper: row 1 is the bottom row (the first
/// woven), column 1 the leftmost. Storage is row-major from row 1.
class KnitMap {
public:
  KnitMap() = default;
  KnitMap(int rows, int cols, Cell fill = Cell::white)
      : rows_(rows), cols_(cols), cells_(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), fill) {}

  int rows() const { return rows_; }  ///< N
  int cols() const { return cols_; }  ///< M
  Cell at(int row, int col) const { return cells_[index(row, col)]; }
  void set(int row, int col, Cell c) { cells_[index(row, col)] = c; }
  bool operator==(const KnitMap&) const = default;

private:
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row - 1) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(col - 1);
  }
  int rows_ = 0;
  int cols_ = 0;
  std::vector<Cell> cells_;
};

}  // namespace weave::wcode
