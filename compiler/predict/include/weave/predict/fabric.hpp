// The woven fabric as the machine makes it, read from the W-code alone (B, C, D rows, @stitch, @row length_mm).
#pragma once

#include <vector>

#include "weave/wcode/program.hpp"

namespace weave::predict {

/// A pick of one warp: where weft row `row` crosses warp `warp` (both 1-based, as in the W-code).
struct Node {
  int row = 0;
  int warp = 0;
};

enum class Thread { warp, weft };

/// A thread segment between two nodes with its rest length from the W-code. A warp segment
/// joins consecutive picks of one warp (rest = s_h x the warp's releases between them, 0 when
/// the warp was held: the picks are sewn together); a weft segment joins neighbouring warps of
/// one row (rest = the row's @row length_mm / its woven columns).
struct Segment {
  int a = 0, b = 0;  ///< node ids
  double rest_mm = 0;
  Thread thread = Thread::warp;
  int warp = 0;  ///< warp segments: the warp; weft segments: the left warp of the column
  int row = 0;   ///< weft segments: the row; warp segments: the upper pick's row
};

/// A cell of the fabric: column c woven in row r and, next, in row r2 > r: nodes
/// (r, c), (r, c + 1), (r2, c + 1), (r2, c) counter-clockwise in (warp, row).
struct Cell {
  int v[4] = {0, 0, 0, 0};
  int row = 0, column = 0;
  double rest_width_mm = 0, rest_height_mm = 0;  ///< mean weft rest, mean warp rest of its sides
};

struct Fabric {
  double stitch_width_mm = 0;   ///< s_w from @stitch width_mm
  double stitch_height_mm = 0;  ///< s_h from @stitch height_mm
  int rows = 0;                 ///< weaving rows N + 1
  int warps = 0;                ///< warp threads M + 1
  std::vector<Node> nodes;
  std::vector<Segment> segments;
  std::vector<Cell> cells;
  /// node id of (row, warp), or -1: index (row - 1) * warps + (warp - 1).
  std::vector<int> node_at;
  /// Per row: the warps its weft turns at, `@row first= last=` when given, else its first and last
  /// released warp (0, 0 for a row that releases nothing); its @row length_mm.
  std::vector<int> first_warp, last_warp;
  std::vector<double> row_length_mm;

  int node(int row, int warp) const {
    return node_at[static_cast<std::size_t>(row - 1) * static_cast<std::size_t>(warps) + static_cast<std::size_t>(warp - 1)];
  }
};

/// The fabric of a checked program (wcode::check_wcode ok). Per weaving row r the weft runs
/// between the warps its `@row first= last=` names (where the weft turns), or, without them
/// (older W-code), from the first to the last warp whose C bit is 1; the columns between them
/// are woven and each warp from the first to the last gets a node. A release outside first..last
/// is a float: no node, its s_h goes to the warp's segment to its next pick. Each C line of row r
/// whose bit j is 1 releases s_h of warp j before pick r (k C lines with the bit: k s_h); picks of
/// one warp are joined in row order by warp segments whose rest is s_h times the releases from the
/// row after the lower pick to the upper pick (held = 0 = sewn).
/// Throws diag::UserError (located at the directive, or the file) when the program has no
/// `@stitch width_mm= height_mm=`, a row lacks `@row length_mm`, a row's `first`/`last` lie
/// outside 1..warps or are reversed, or no row releases a warp.
/// Complexity O(rows x warps).
Fabric fabric_of(const wcode::Program& program, const std::string& file = "<wcode>");

/// The fabric's edge, from its structure alone: each row's first and last pick (where its weft
/// turns, Fabric::first_warp / last_warp) unless rows both before and after it turn beyond it (a
/// short row's turn lies inside the fabric), and every pick of the first and the last row that has
/// picks. Node ids, ascending, each once. Complexity O(rows x warps).
std::vector<int> edge_nodes(const Fabric& f);

/// The same piece woven flat, the paper's 2D control: one C line a row, every bit 1 (every warp
/// released one s_h every row) and every row's weft s_w x (warps - 1), across the whole width (`@row first=1 last=warps`
/// where the row names its turns).
wcode::Program flat_woven(const wcode::Program& program);

}  // namespace weave::predict
