// Pass "remesh": isotropic remeshing so that edges are short against the stitch size, boundary kept.
#pragma once

#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// True when the mesh has edges long against `target_edge_mm` = min(s_w, s_h): 95th percentile
/// above 3 x target, i.e. one straight edge would carry three or more stitches. Shorter edges
/// are kept as they are: the mesh IS the surface, the field is extrapolated to second order on
/// it, and the isocurves are exact on its faces (measured: warp lengths within 0.1 % of exact
/// geodesics on the shared meshes at 1.3 mm edges and on the same meshes scaled x 2).
bool needs_remesh(const Mesh& m, double target_edge_mm);

/// CGAL isotropic remeshing (split, collapse, flip, tangential relaxation; `iterations` rounds)
/// to edges of about `target_edge_mm`. Boundary vertices are kept where they are; boundary edges
/// longer than 4/3 target are split first. Input: a checked manifold, oriented disk; output the
/// same topology. Complexity O(F' log F') per iteration, F' the output face count.
Mesh remesh_surface(const Mesh& m, double target_edge_mm, int iterations = 3);

}  // namespace weave::geom
