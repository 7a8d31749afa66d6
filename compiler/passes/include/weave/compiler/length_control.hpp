// Pass "lengths": the map's stitch counts against the warps' demanded lengths (length control).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "weave/compiler/warp_result.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/knit_map.hpp"

namespace weave::compiler {

/// Column j's allowed stitch count: between its two warps' lengths / s_h, widened by
/// max(2 stitches, 3 % of the larger).
struct ColumnBound {
  double lo = 0, hi = 0;  ///< min and max of L_j / s_h and L_{j+1} / s_h
  double slack = 0;       ///< allowed excess beyond [lo, hi], stitches
};

/// Per column: [min, max] of its two warps' lengths in stitches, and the slack.
std::vector<ColumnBound> column_bounds(const std::vector<double>& warp_lengths_mm, double s_h);

/// A warp's floats that have fewer rows between their lips than releases wanted (all such gaps of
/// the warp together): those rows, the releases, and the most rows any row order of the stitch mesh
/// could put there (rows_between_at_most).
struct FloatRows {
  int between = 0;
  int wanted = 0;
  int most = 0;
};

/// The most releases a float may carry in one row (float_releases_per_row) and the machine's
/// stitch_height_max it comes from (none: no machine, one a row), for the short-float advice.
struct FloatLimit {
  int per_row = 1;
  std::optional<double> stitch_height_max_mm;
};

struct LengthReport {
  std::vector<WarpResult> warps;        ///< left to right, one per warp (M + 1)
  std::vector<int> column_stitches;     ///< per column (M): stitches of K, held ones included
  double worst_column_excess = 0;       ///< stitches beyond the allowed band (0 = all within)
  int worst_column = 0;                 ///< 1-based, 0 when all within
  double worst_warp_error_mm = 0;       ///< max |mapped - demanded|
  double worst_warp_error_stitches = 0; ///< the same in stitch heights
  int worst_warp = 0;                   ///< 1-based
  int warps_within_one_stitch = 0;      ///< warps with |mapped - demanded| <= s_h
  int warps_20mm = 0;                   ///< warps demanding >= 20 mm
  int warps_20mm_within_one_stitch = 0; ///< of those, within one s_h
  /// Of the warps of >= 20 mm, those whose every release (floats included: stitches x s_h) is within
  /// one s_h of their isocurve's length with its gaps bridged (length_mm + float_mm), and the worst.
  int warps_20mm_released_within_one_stitch = 0;
  double worst_released_error_stitches = 0;
  int worst_released_warp = 0;          ///< 1-based, 0 when no warp of >= 20 mm
  int floats_short = 0;                 ///< warps whose floats are more than one s_h shorter than their gaps
  std::vector<diag::Diagnostic> warnings;
};

/// Length control per warp and per column. `woven[j-1]` is the number of stitches the final
/// weaving map weaves on warp j (for a surface: wcode::woven_stitches of the map built from
/// the stitch mesh); mapped_length_mm = woven x s_h. A warp woven more than one stitch height
/// away from its demanded length gets a warning naming it, its distance from the source and
/// `warp_places[j-1]` (where on the warp the length went missing); no per-warp warnings when
/// `warp_places` is empty (a chart demands nothing). Columns outside their band (column_bounds)
/// are warnings as well.
/// Complexity: O(N * M).
/// `held[c-1]` (empty = none) is the number of column c's stitches whose warps are held (half-row
/// stitches of rule-4 repairs: they add weft but no length), left out of the column's band count.
/// `float_mm[j-1]` and `float_stitches[j-1]` (empty = none): what warp j's floats must bridge
/// across its isocurve's gaps and the float releases `woven` counts for them. The per-warp check
/// compares the releases on the surface (woven - float_stitches) with the isocurve's length; a
/// float shorter than its gap by more than one s_h is reported on its own: even `limit.per_row`
/// releases in every row between its lips do not reach the gap (one warning naming the warps, with
/// `float_rows[j-1]` when given, and advice from it: whether any row order has more rows there;
/// below wcode::kMaxReleasesPerRow a row, that a smaller stitch height or a machine with a larger
/// `stitch_height_max` releases more a row, since the rows beside a gap and the releases it needs
/// scale alike with 1 / s_h; and that moving the gap lengthens the float). The columns' bands are
/// those of the lengths on the surface.
LengthReport length_control(const wcode::KnitMap& K, const std::vector<int>& woven,
                            const std::vector<double>& warp_lengths_mm, const std::vector<double>& warp_distances_mm,
                            double s_h, const diag::Location& where, const std::vector<std::string>& warp_places,
                            const std::vector<int>& held = {}, const std::vector<double>& float_mm = {},
                            const std::vector<int>& float_stitches = {},
                            const std::vector<FloatRows>& float_rows = {}, const FloatLimit& limit = {});

/// The stitches a chart's literal weaving map (Steps 1-5) weaves on each warp, from K alone:
/// see length_control(K, L, D, s_h, where) below.
std::vector<int> chart_woven_stitches(const wcode::KnitMap& K);

/// Length control of a chart's literal weaving map. A warp's mapped length is what the weaving map (Sec. 4.2) releases
/// while the warp is inside the fabric: warp j (1..M+1) counts knitting row i when
/// K(i, j) is a stitch (Step 2 makes W(i+1, j) magenta; Step 5 may turn it green, both
/// release), or when K(i, j) is white (or j = M + 1) and the last non-white cell of row i
/// is a stitch at column j - 1 (Step 3 extends that magenta to warp j). Gray cells hold
/// (blue); white cells elsewhere release a float outside the piece and do not count;
/// the weaving map's first row (Step 4's copy) is the set-up shed and does not count.
/// mapped_length_mm = that count x s_h.
///
/// In: K (N x M), demanded lengths and distances of the M + 1 warps, s_h, and where to
/// point warnings. Out: per-warp results, column counts, worst errors; a warning per
/// column outside its band (so the user sees where the short rows could not follow), none
/// per warp. Complexity: O(N * M).
LengthReport length_control(const wcode::KnitMap& K, const std::vector<double>& warp_lengths_mm,
                            const std::vector<double>& warp_distances_mm, double s_h, const diag::Location& where);

}  // namespace weave::compiler
