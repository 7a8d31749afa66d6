// Pass "stitches": the final stitch mesh (as knitted) written as PLY, and its stitch-size statistics.
#pragma once

#include <map>
#include <string>

#include "weave/compiler/build_knit_map.hpp"
#include "weave/compiler/link_strips.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::compiler {

/// The stitch mesh as knitted (what the PLY holds): faces with their 1-based knitting-map row,
/// and the warps as vertex-id polylines, one per piece between gaps (warp = 1-based warp index).
struct KnittedMesh {
  std::vector<Eigen::Vector3d> vertices;
  struct Face {
    std::vector<int> v;
    int row = 0;
  };
  std::vector<Face> faces;
  struct WarpPiece {
    int warp = 0;
    std::vector<int> v;
  };
  std::vector<WarpPiece> warps;
};

struct StitchOutput {
  std::map<std::string, double> stats;
  KnittedMesh mesh;
  /// Per knitting row (index row - 1): the weft's length on the surface across the row, the sum
  /// of the widths (as in stitch_width_*; a half-row stitch as wide as the stitch it copies) of its
  /// stitches whose column lies between the warps its weft turns at (`row_turns`): a turn
  /// triangle beyond them (its apex warp held, jacquard down in both rows of the turn) binds no
  /// weft, the weft turns at the last released warp. mm.
  std::vector<double> row_weft_mm;
};

/// Statistics of the stitches that made it into K, against s_w and s_h (all mm unless said):
/// stitch_width_{mean,min,max}_mm (distance between a stitch's left and right sides' midpoints;
/// a triangle's apex is its degenerate side), stitch_height_{mean,min,max}_mm (quads: mean of
/// the two side lengths), stitch_width_rel_error / stitch_height_rel_error (mean / target - 1),
/// stitch_distortion (RMS over the quads of w/s_w - 1 and h/s_h - 1, both terms: the score term of
/// source = auto, docs/geometry.md), stitch_quads, stitch_triangles, stitches_added (half rows), stitches_dropped (repairs),
/// stitch_rows (N), rule4_repairs.
///
/// When `ply_path` is not empty, also writes the mesh there: ASCII PLY, one face per stitch in
/// K (quads and triangles; a triangle at the piece's edge, where its row ends against white,
/// becomes a quad by splitting its apex along the warp, as knitted), plus a synthesised quad
/// per half-row stitch (the nearest stitch of its column moved by one stitch height), each
/// face coloured by its K row (alternating light/dark hues). Throws diag::UserError when the
/// file cannot be written.
/// `row_turns`: per weaving row (N + 1), the warps its weft turns at (the weaving pass's), or empty
/// (every stitch counts in its row's weft).
/// Returns the statistics, the knitted mesh and each row's weft length on the surface. Complexity: O(F + added * N).
StitchOutput stitch_output(const StitchMesh& mesh, const KnitMapBuild& build, double s_w, double s_h,
                           const std::vector<wcode::RowTurns>& row_turns, const std::string& ply_path);

}  // namespace weave::compiler
