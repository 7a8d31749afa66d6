// Pass "surface input" for the stdlib's parametric surfaces: meshed with near-uniform, well-shaped triangles.
#pragma once

#include "weave/geom/job.hpp"
#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// Meshes `spec` (kind != mesh_file) with edges of about `edge_mm`. Shapes, in mm, normal
/// pointing away from the viewer's inside (outward / +z), boundary one loop:
///  - hemisphere{radius}: the sphere |p| = radius, z >= 0 (pole at +z).
///  - cap{radius, angle}: the same sphere, polar angle <= angle (degrees, 0 < angle <= 180).
///  - cylinder{radius, angle, length}: axis along y, p = (r sin a, y, r cos a) with
///    |a| <= angle/2 (degrees, <= 360 excluded) and |y| <= length/2: rulings parallel to y.
///  - plate{width, height}: z = 0, |x| <= width/2, |y| <= height/2.
///  - saddle{width, height, depth}: z = depth ((2x/width)^2 - (2y/height)^2) over the plate.
///  - triple_peak{width, height, peak}: z = peak * sum of three Gaussian bumps (sigma =
///    min(width, height)/6) at (-width/4, -height/4), (width/4, -height/4), (0, height/4).
/// Spheres are meshed in rings of constant polar angle, cylinders and plates as regular grids;
/// saddle and triple peak as a fine grid that is isotropically remeshed and projected back.
/// Throws diag::UserError at spec.where for a missing or out-of-range parameter.
/// Complexity O(area / edge_mm^2).
Mesh parametric_surface(const SurfaceSpec& spec, double edge_mm);

/// Whether parametric_surface's mesh of this kind is, by how its faces are indexed, manifold,
/// consistently oriented, one piece and a disk with no duplicate face, for every valid parameter
/// and edge length: the spheres' rings (each ring zipped to the next by azimuth, the pole's fan
/// closed) and the cylinder's and plate's grids. Not the saddle and the triple peak (remeshed),
/// nor mesh files. check_surface may then run Scans::by_construction (tested across each kind's
/// parameter range against the full scans).
bool combinatorics_by_construction(SurfaceKind kind);

/// The largest distance (mm) between a chord of the meshes of stdlib_edge_mm and their surface.
inline constexpr double kStdlibSagittaMm = 0.0025;

/// The edge length (mm) the pipeline meshes `spec` at: min(s_w, s_h), lengthened up to the stitch
/// width s_w where the surface is flat enough that a chord stays within kStdlibSagittaMm of it:
/// on the spheres and cylinders of radius R up to sqrt(8 R kStdlibSagittaMm) (R = 50 mm: 1 mm,
/// R = 92 mm: 1.36 mm), on the plate s_w. The saddle and the triple peak, whose curvature varies,
/// keep min(s_w, s_h). A larger sphere is flatter: it needs fewer triangles per area for the same
/// fidelity, and the field, isocurves and stitch mesh scale with the triangle count. Throws like
/// parametric_surface for a missing or out-of-range radius.
double stdlib_edge_mm(const SurfaceSpec& spec, double stitch_width_mm, double stitch_height_mm);

}  // namespace weave::geom
