// Pass "extrema": local maxima and minima of the distance strictly inside the surface.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "weave/geom/mesh.hpp"

namespace weave::geom {

struct Extremum {
  int vertex = -1;
  Eigen::Vector3d position;  ///< mm
  double distance_mm = 0;    ///< D at the extremum
  double prominence_mm = 0;  ///< how far D must fall (max) or rise (min) before the region reaches the boundary or a higher extremum
  bool maximum = true;
};

/// Interior local maxima and minima of the field D (#V, mm) on m, by 0-dimensional persistence:
/// vertices are swept by decreasing D (increasing for minima), joined to their settled
/// neighbours with a union-find; a region born at an interior vertex dies when it meets the
/// boundary or an older region, and is reported when it lived longer than `tolerance_mm`
/// (so discretisation ripples are ignored). Boundary vertices are never extrema.
/// Sorted by decreasing prominence. Complexity O(V log V).
std::vector<Extremum> interior_extrema(const Mesh& m, const Eigen::VectorXd& D, double tolerance_mm);

namespace detail {
struct Topology;
}
/// The same with m's adjacency given (callers inside weave::geom that already hold it, such as
/// the source screening, whose candidates run on several threads at once).
std::vector<Extremum> interior_extrema(const Mesh& m, const detail::Topology& t, const Eigen::VectorXd& D, double tolerance_mm);

}  // namespace weave::geom
