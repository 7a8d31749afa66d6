// Pass "isocurves": the warp polylines D = k * spacing by marching triangles.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "weave/geom/mesh.hpp"
#include "weave/geom/warp_curves.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::geom {

/// Level sets of the piecewise-linear field D (#V, mm) on m at D = k * spacing_mm for every
/// integer k with min D < k * spacing < max D by more than 0.01 spacing (levels on or grazing the
/// boundary at the field's extremes are not woven; d = 0 is kept when the source is there), sorted by k. Each is extracted by marching
/// triangles over the edge adjacency (vertices exactly on the level count as above it) and
/// oriented by the contract in warp_curves.hpp. Consecutive duplicate points are merged.
/// When a level has several pieces, pieces shorter than 2 x spacing are dropped first (a note
/// per piece goes to `notes` when given): ripples of the field, loops around them. An open one of
/// at least spacing / 4 that cuts a corner off the boundary (it lies beside the level's whole
/// pieces along their direction, without overlapping them) is kept as a piece of the warp, with a
/// note, unless allow_fold_back (on a darted surface the short pieces are a dart's lips).
/// Postcondition, else diag::UserError at `where`: every level is open polylines from
/// boundary to boundary, normally one; several pieces are accepted as one warp with gaps
/// (Isocurve::piece_begin) only when they follow each other along the curve direction
/// (projections on the mean direction disjoint, each running forward). A closed loop, or
/// pieces that fold back over each other, is refused naming k, the distance, points on it,
/// and suggesting `darts = auto` or a dart. With allow_fold_back (the surface has darts, whose
/// two lips end warps by design) folded pieces are kept, ordered by their middles along the
/// mean direction (pieces that start at the same lip, a loop around the dart's extremum and an
/// arc around the cut's end, then come in the order the neighbouring warps pass them, so the
/// strips on both sides can link them); closed loops are still refused. Levels that touch the field's
/// extreme values only at isolated vertices (zero length) are dropped.
/// Complexity O(F) per level.
std::vector<Isocurve> isocurves(const Mesh& m, const Eigen::VectorXd& D, double spacing_mm,
                                const diag::Location& where, std::vector<diag::Diagnostic>* notes = nullptr,
                                bool allow_fold_back = false);

}  // namespace weave::geom
