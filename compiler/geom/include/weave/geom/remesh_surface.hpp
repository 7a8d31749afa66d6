// Pass "remesh": isotropic remeshing so that edges are short against the stitch size, boundary kept.
#pragma once

#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// True when the mesh has edges much longer than `target_edge_mm` (95th percentile above
/// 2 x target) and so needs `remesh_surface` before the field is computed.
bool needs_remesh(const Mesh& m, double target_edge_mm);

/// CGAL isotropic remeshing (split, collapse, flip, tangential relaxation; `iterations` rounds)
/// to edges of about `target_edge_mm`. Boundary vertices are kept where they are; boundary edges
/// longer than 4/3 target are split first. Input: a checked manifold, oriented disk; output the
/// same topology. Complexity O(F' log F') per iteration, F' the output face count.
Mesh remesh_surface(const Mesh& m, double target_edge_mm, int iterations = 3);

}  // namespace weave::geom
