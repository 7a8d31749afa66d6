// Pass "strips": neighbouring sampled warps linked into strips of quads and short-row triangles.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "weave/compiler/sample_warps.hpp"

namespace weave::compiler {

/// A stitch of the stitch mesh, in column `column` (0-based, between warps column and
/// column + 1). Segment s of a warp joins its samples s and s + 1.
///  - quad:      left side = segment left_seg of the left warp, right side = right_seg of the right warp.
///  - tri_left:  base = left_seg on the left warp, apex = sample `apex` of the right warp
///               (a row arriving from the left turns here: it ends on the right).
///  - tri_right: base = right_seg on the right warp, apex = sample `apex` of the left warp
///               (a row arriving from the right turns here).
enum class FaceKind : unsigned char { quad, tri_left, tri_right };

struct StitchFace {
  int column = 0;
  FaceKind kind = FaceKind::quad;
  int left_seg = -1;   ///< segment on warp `column`, -1 for tri_right
  int right_seg = -1;  ///< segment on warp `column + 1`, -1 for tri_left
  int apex = -1;       ///< triangles: the apex sample index on the other warp
};

/// The stitch mesh: faces per column, listed bottom to top. Vertices are the warps'
/// samples (vertex id = offset[warp] + sample).
struct StitchMesh {
  std::vector<SampledWarp> warps;
  std::vector<int> offset;                  ///< #warps + 1 prefix sums of sample counts
  std::vector<StitchFace> faces;
  std::vector<std::vector<int>> columns;    ///< #warps - 1 lists of face ids, bottom to top
  std::vector<int> uncovered;               ///< per column: warp segments left without a stitch
  int columns_count() const { return static_cast<int>(columns.size()); }
  /// Vertex ids of face f, counter-clockwise seen from the surface normal (3 or 4).
  std::vector<int> face_vertices(int f) const;
};

/// Tuning of the strip optimisation (defaults follow Liu et al. 2021).
struct LinkOptions {
  double stitch_width_mm = 2.0;   ///< s_w: bridges longer than s_w + 2 s_h are not candidates
  double stitch_height_mm = 1.0;  ///< s_h (the samples' nominal spacing)
  double apex_weight = 100.0;     ///< attraction of a turn to the same-side turns of the previous strip
  double apex_tail = 0.01;        ///< beyond the attraction's reach: cost per mm to the previous strip's nearest same-side turn (ties go to the nearer)
  double apex_tail_reach = 50.0;  ///< the tail grows up to this distance, in s_w
  double steep_penalty = 10.0;    ///< factor on 3:1 and 1:3 steps
  double shear_weight = 300.0;    ///< cost of a rung sheared beyond shear_lock_deg, in s_w per unit of sin(shear) beyond it
  double shear_lock_deg = 40.0;   ///< a rung's angle off square to its warps' tangent from which shear_weight applies
  double skip_weight = 25.0;      ///< cost of a jump, in s_w per coarse step left unlinked, plus apex_weight
  double gap_skip_weight = 25.0;  ///< cost, in s_w, of each coarse step of a warp left unlinked beside the other warp's gap (the hole's side)
  double end_skip_weight = 125.5; ///< the same beside the other warp's end, when the strip on the warp's other side reaches the step: the dearest turn (skip_weight + apex_weight + apex_tail apex_tail_reach) without its shear term
};

/// Links warp j and j + 1 for every j by a shortest path over candidate bridges
/// ("coarse" sample pairs (2i, 2k) closer than s_w + 2 s_h, consistently oriented), with
/// steps 1:1 (two quads), 2:1 and 1:2 (two quads and one short-row turn: two triangles
/// sharing an apex), 3:1 and 1:3 (two turns, penalised), and jumps that leave coarse
/// steps unlinked at (skip_weight + apex_weight + apex_tail apex_tail_reach + 4 shear_weight (1 - sin shear_lock_deg)) * s_w each (dearer than any turn) (warps overhanging a steep edge, gaps between
/// a warp's pieces; any bridge may start or end the path, paying for what it leaves). A step costs the length of the rungs it adds; a turn adds
/// apex_weight * s_w * (1 - exp(-(d / 2 s_h)^2)) + apex_tail * min(d, apex_tail_reach * s_w), d = distance to the nearest same-side
/// apex of strip j - 1 beyond one s_w, so turns line up into wedges across columns, and a turn that cannot
/// line up goes to the nearer of equally good places, not to the one the search meets first. Each rung
/// also costs shear_weight * s_w * max(0, sin(shear) - sin(shear_lock_deg)), its shear the angle
/// between the rung and its two warps' mean tangent off square: the attraction may not hold a turn
/// back while the rows before it slant beyond what a woven stitch shears (docs/knitmap.md).
/// Beside the other warp's gap a warp's steps left unlinked cost gap_skip_weight * s_w each instead (they
/// face the hole), and beside its end, where the strip on the warp's other side reaches them,
/// end_skip_weight * s_w: the last rungs before a gap or an end need not slant as far as a bridge
/// reaches to save a full skip.
/// Turn layout (what the knitting-map pass relies on): a right-ending turn's two
/// triangles use left segments (2t+2, 2t+3), a left-ending turn's right segments
/// (2u+1, 2u+2); quads preserve segment parity, so each row has one parity.
///
/// In:  >= 2 sampled warps, left to right. Out: the stitch mesh (warps moved in).
/// A gap between two pieces of a warp (off the surface) is only ever crossed by a skip.
/// Postconditions (checked): per column, faces use each warp segment at most once and
/// in increasing order on both sides, never a gap segment; triangle apices lie on the
/// face's other warp.
/// Complexity: per column O(A log B) to find the candidate bridges (far from them a row of the
/// (A, B) grid is crossed by jumps along B's length) and O(C + A + D) for the stitch steps and jump
/// minima (A, B: coarse samples per warp; C candidates, ~4-8 A in practice; D how far the bridges'
/// band moves in B over the column); besides, the reach test of the strip's ends: each coarse sample
/// of both warps against the warp beyond it, walked by the same jumps along its length (O(A * B) only
/// at worst, for warps that wind back within reach); O(M * A * B) at worst (M columns).
StitchMesh link_strips(std::vector<SampledWarp> warps, const LinkOptions& options);

}  // namespace weave::compiler
