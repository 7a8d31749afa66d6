// Pass "knitmap": rows traced through the stitch mesh, ordered, repaired for rule 4, laid out as K.
#pragma once

#include <utility>
#include <vector>

#include "weave/compiler/link_strips.hpp"
#include "weave/wcode/knit_map.hpp"

namespace weave::compiler {

/// A stitch added by a half-row repair: it has no face in the stitch mesh.
struct AddedStitch {
  int row = 0;  ///< 1-based map row
  int col = 0;  ///< 1-based map column
};

struct KnitMapBuild {
  wcode::KnitMap map;
  std::vector<int> face_row;          ///< per stitch-mesh face: its 1-based map row, 0 if a repair dropped it
  std::vector<AddedStitch> added;     ///< stitches added by half-row repairs
  int traced_rows = 0;                ///< rows traced through the mesh (= map rows N)
  int repaired_turns = 0;             ///< consecutive-row pairs whose ends had to be moved (rule 4)
  int dropped_stitches = 0;           ///< mesh faces removed by those repairs
  /// Per map row (index = row - 1): the map rows (1-based) directly above it in some column of the
  /// stitch mesh, the relation every row order must keep (repairs do not change it).
  std::vector<std::vector<int>> rows_above;
};

/// Builds the knitting map K (N rows x M columns, row 1 at the bottom) from the stitch mesh.
///  1. Traces rows: a row enters a face through its left side and leaves through its right
///     side onto the neighbouring column's face on the same warp segment; a triangle, or a
///     warp segment with no stitch on the other side, ends it. Rows are contiguous column runs.
///  2. Orders rows by a topological sort of "directly below in some column" (acyclic: rows
///     are non-crossing), choosing among the ready rows the one whose end meets the previous
///     row's end (rule 4), then the lowest (longest-path level); tried with row 1 going
///     left-to-right and right-to-left, keeping the order that needs fewer repairs.
///  3. Assigns alternating directions and repairs each consecutive pair whose meeting ends are
///     more than one column apart by extending one row (a half row: stitches added, which have
///     no face and hold their warps) and/or shortening the other (stitches dropped), choosing the
///     cheapest move. Every cost term is >= 0: each warp segment left without a stitch (that warp
///     woven a stitch short), growth of a column's distance from `target[c]` = [lo, hi]
///     (stitches, the column's two warp lengths / s_h), cells changed, half rows outside a
///     column's span. Of the two orders, one needing no repair always wins, else the cheaper.
///  4. Fills cells: stitches '>'/'<' by row direction, gray between a column's first and last
///     stitch, white outside.
///
/// Postcondition (checked; a failure is an internal error, never output): K keeps rules 1-4
/// and the white/gray rule (wcode::check_knit); M = mesh columns; every kept face has a row.
/// Complexity: O(F + R log R + R * r + repairs * M), F faces, R rows, r ready rows at a time.
KnitMapBuild build_knit_map(const StitchMesh& mesh, const std::vector<std::pair<double, double>>& target);

/// The most rows any order of `build`'s rows can place between map rows a < b (1-based): the rows
/// neither below a nor above b through chains of `rows_above` (those must come before a, or after b,
/// in every order; the others can all be put between them, rule 4 aside, so this bounds what any
/// order gives, e.g. the rows a float across a gap between picks in rows a and b can release in).
/// Complexity: O(N + the relation's pairs).
int rows_between_at_most(const KnitMapBuild& build, int a, int b);

/// rows_between_at_most for many pairs of one build: the inverse relation is made once, each
/// query then costs O(N + the pairs it reaches). Keeps a reference to `build`.
class RowsBetween {
public:
  explicit RowsBetween(const KnitMapBuild& build);
  int at_most(int a, int b);

private:
  const KnitMapBuild& build_;
  std::vector<std::vector<int>> below_;  ///< per row (index = row - 1): the rows directly below it
  std::vector<char> forced_;
  std::vector<int> stack_;
};

}  // namespace weave::compiler
