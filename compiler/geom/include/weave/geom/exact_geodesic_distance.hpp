// Oracle: exact polyhedral geodesic distance (CGAL Surface_mesh_shortest_path, Xin-Wang).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// Exact geodesic distance (mm) on the polyhedral surface m from the source vertices and
/// `edge_points` evenly spaced interior points of every edge joining two sources (the same
/// source as geodesic_distance). For tests and measurements only: O(F^2) time and memory in
/// practice (0.1 s at 4k faces, 4 s / 0.7 GB at 30k). Checks every distance is finite.
Eigen::VectorXd exact_geodesic_distance(const Mesh& m, const std::vector<int>& sources, int edge_points = 7);

}  // namespace weave::geom
