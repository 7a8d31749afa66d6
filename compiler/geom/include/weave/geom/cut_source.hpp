// Pass "source": embed the geodesic source in the mesh and decide the sign of the distance.
#pragma once

#include <vector>

#include "weave/geom/job.hpp"
#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// The mesh with its source embedded as vertices (distance 0 there).
struct SourceCut {
  Mesh mesh;                  ///< the input mesh, refined along the source
  std::vector<int> source;    ///< vertices where the distance is 0
  std::vector<int> side;      ///< #V: +1 or -1 (sign of the distance), 0 on the source
  bool is_signed = false;     ///< true when the source splits the surface in two sides
};

/// Embeds `spec` in `m` (a checked disk, mm):
///  - plane(normal, point): every edge crossing the plane is split at the exact crossing and
///    the crossed faces retriangulated, so the source is the exact plane section (vertices
///    closer than 1e-3 x mean edge length to the plane are moved onto it: no slivers). side = sign of
///    normal . (p - point): positive on the side the normal points to.
///  - polyline(points): each point snaps to the nearest vertex; consecutive points are joined
///    by their normal section (the mesh cut exactly by the plane through both points that
///    contains their mean normal: a geodesic on planes, along cylinder rulings and on spheres,
///    close to one elsewhere), falling back to the shortest edge path. When the curve splits the surface, the side to the
///    RIGHT of the direction of travel (first point to last, surface normal up) is positive;
///    walking from -y to +y over a surface whose normal points to the viewer, right is +x,
///    the same as plane(normal = [1, 0, 0]).
///  - boundary(from, to): the shorter of the two boundary arcs between the boundary vertices
///    nearest `from` and `to`; unsigned (all positive).
///  - point(p): the vertex nearest p; unsigned.
/// Throws diag::UserError at spec.where when the source misses the surface.
/// Complexity O(F log F).
SourceCut cut_source(const Mesh& m, const SourceSpec& spec);

namespace detail {
/// cut_source with m's `detail::mean_edge_length(m)` given (a plane cut snaps the vertices within 1e-3 of
/// it onto the plane), for a caller that cuts one mesh many times (`source = auto`'s screening): the same cut.
SourceCut cut_source(const Mesh& m, const SourceSpec& spec, double mean_edge);
}  // namespace detail

}  // namespace weave::geom
