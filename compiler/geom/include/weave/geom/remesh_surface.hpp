// Pass "remesh": isotropic remeshing so that edges are short against the stitch size, boundary kept.
#pragma once

#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// True when the mesh's edges are long against the warp spacing: 95th percentile above
/// 2 x s_w, so that a triangle would hold more than one warp and the linear interpolation of
/// the field inside it would shape the warps. Shorter edges are kept: the mesh IS the surface,
/// the field is extrapolated to second order on it, and the isocurves are exact on its faces,
/// whatever the stitch height (measured: warp lengths within 0.16 % of exact geodesics on the
/// shared meshes at 1.3-1.9 mm edges, the same relative error at twice the scale).
bool needs_remesh(const Mesh& m, double stitch_width_mm);

/// CGAL isotropic remeshing (split, collapse, flip, tangential relaxation; `iterations` rounds)
/// to edges of about `target_edge_mm` (the pipeline uses max(min(s_w, s_h), s_w / 2)). Boundary vertices are kept where they are; boundary edges
/// longer than 4/3 target are split first. Input: a checked manifold, oriented disk; output the
/// same topology. Complexity O(F' log F') per iteration, F' the output face count.
Mesh remesh_surface(const Mesh& m, double target_edge_mm, int iterations = 3);

}  // namespace weave::geom
