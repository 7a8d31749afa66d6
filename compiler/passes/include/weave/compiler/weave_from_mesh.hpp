// Pass "weaving": the weaving map from the stitch mesh (which warps each knitting row's stitches use).
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "weave/compiler/build_knit_map.hpp"
#include "weave/compiler/link_strips.hpp"
#include "weave/wcode/warp_usage.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::compiler {

/// A warp's float across one gap (its isocurve leaves the surface and comes back, e.g. across
/// an armhole): released, not woven, in rows between its last pick below and its first above.
struct GapFloat {
  int warp = 0;            ///< 1-based
  int below = 0, above = 0;  ///< knitting rows of the picks on the gap's lips (the float lies in rows below+1..above-1)
  double gap_mm = 0;       ///< 3D distance between the lips
  int releases = 0;        ///< float releases of s_h placed in those rows (all of them, over every row)
  int wanted = 0;          ///< its share of the warp's float total (the warp rounded once, see weave_from_mesh), before the rows between cap it
  int rows_free = 0;       ///< rows between the lips (at most rows_free x per_row releases fit)
  int per_row = 1;         ///< the most releases one of those rows may carry (float_releases_per_row)
  int rows_most = 0;       ///< the most rows any row order of the stitch mesh puts there (rows_between_at_most)
};

struct MeshWeaving {
  wcode::WarpUsage usage;     ///< N x (M+1): knitting row i uses a segment of warp j
  wcode::WeavingMap weaving;  ///< wcode::build_weaving_map(K, usage), then the floats released (green)
  /// Per weaving row (N+1): where its weft turns, the first and last warp it weaves (its
  /// released span before the floats, which lie outside it, are added).
  std::vector<wcode::RowTurns> row_turns;
  std::vector<GapFloat> floats;  ///< one per gap between two used pieces of a warp, left to right
  std::vector<double> float_mm;  ///< per warp (M+1): the length its floats must bridge (its gaps' lips), mm
  std::vector<int> float_stitches;  ///< per warp (M+1): its float releases
  /// Per warp (M+1): its non-gap segments that no kept stitch uses (left unlinked by the
  /// strips, or dropped by a rule-4 repair), as sample indices [s, s+1]; for diagnostics.
  std::vector<std::vector<int>> unused_segments;
};

/// Builds the usage and the weaving map. Warp j is used by knitting row i when a kept face
/// (build.face_row != 0) of row i has a side on warp j: a quad both of its warps, a
/// triangle the warp of its base (its apex warp is only a turning point and is held).
/// Half-row stitches (build.added) have no face: their warps are held, so a rule-4 repair
/// adds weft but never warp length.
/// Floats (Sec. 4.2: a warp released where it is not woven "will become a floating thread"):
/// where a warp's isocurve has a gap between two pieces that stitches use, the rows between
/// the pick below the gap and the pick above it release the warp (green: C = 1, jacquard down,
/// like the unused warps beside it) about gap / s_h times in all, the warp's gaps sharing the
/// rounding by largest remainder, spread evenly over those rows, so the fabric has a float as
/// long as the gap instead of the two lips sewn together. The warp's whole release is rounded
/// once: its floats total round((pieces + gaps) / s_h) minus its woven stitches, clamped to
/// within one s_h of the gaps, so they take up what the woven pairs' rounding left and woven +
/// floats is within one s_h of the path with its gaps (rounded apart, a short kept piece's pair
/// and the float could add to 1.5 s_h). Without a gap of s_h / 2 or more (lips that meet) the
/// floats are round(gaps / s_h) on their own. A row may release a float up to
/// `per_row` stitch heights (WeavingMap::set_releases, one C line each; float_releases_per_row
/// from the machine): a gap with fewer rows than it needs releases gets more than one in a row,
/// the rows' counts differing by at most one (every row floor(n / rows), the n mod rows extra
/// ones spread evenly); one with fewer than its need / per_row gets per_row in every row
/// (GapFloat::releases < the need; length control then names the warp as short). Only a float's
/// cells (rows between its lips, the warp unused) release more than one; a woven cell one.
/// Postconditions (checked): a row uses at most one segment per warp (rows cross each warp
/// once), so each warp's usage count is the number of its segments that kept faces use;
/// every used segment is on the surface (no gap).
/// Complexity: O(F + N M).
/// A gap across a dart's cut is floated the same way (docs/predict.md, "The turns and the darts"):
/// the lips' distance is where the form puts them, so lips that meet get no release (sewn) and
/// lips that lie apart get a float as long as their distance, not a sewn seam that pulls them together.
MeshWeaving weave_from_mesh(const StitchMesh& mesh, const KnitMapBuild& build, double s_h, int per_row = 1);

/// The most stitch heights a float releases in one row: floor((stitch_height_max + 1e-9) / s_h)
/// (the most C lines the W-code check and the runtime allow at s_h), the
/// machine's bound on one row's release ("above this the beams' release loses the tension",
/// stdlib/machines.weave), at most wcode::kMaxReleasesPerRow C lines and at least one. Without a
/// machine (nullopt), one: the paper's release of "a length s_h" a row.
int float_releases_per_row(double s_h, std::optional<double> stitch_height_max_mm);

}  // namespace weave::compiler
