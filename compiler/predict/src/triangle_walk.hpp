// Closest points on a triangle mesh by walking from a nearby triangle over its adjacency (no tree).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace weave::predict {

/// The nearest point of one triangle to p, and where on the triangle it lies.
struct OnTriangle {
  Eigen::Vector3d point;
  int vertex = -1;  ///< 0..2 when the point is that corner, else -1
  int edge = -1;    ///< 0..2 (edge k runs from corner k to corner k + 1) when on that edge's inside, else -1
};

/// Ericson, Real-Time Collision Detection, 5.1.5: the Voronoi regions of the triangle (a, b, c).
OnTriangle closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c);

/// A triangle soup's adjacency (triangles sharing an edge, triangles around a vertex), for
/// walking from the triangle of a previous answer to the nearest point of a point that moved a
/// little. The walk goes to the neighbour across the edge the nearest point lies on, or to the
/// nearest triangle around the corner it lies on, until the point is inside a triangle (or on
/// a boundary) that no neighbour beats: a local minimum of the distance, which is the global
/// one while the point is nearer to the mesh than the mesh's radius of curvature and than the
/// distance between its sheets. Callers fall back to a tree when the walk gives up.
class TriangleWalk {
public:
  /// V: #V x 3 in mm; T: #T x 3 vertex indices (0-based) of non-degenerate triangles.
  TriangleWalk(const Eigen::MatrixXd& V, const std::vector<Eigen::Vector3i>& T);

  struct Result {
    Eigen::Vector3d point;
    int triangle = -1;  ///< -1: the walk gave up (more than max_steps triangles visited)
  };
  /// From triangle `start` (0 <= start < #T), at most max_steps moves. Deterministic.
  Result walk(const Eigen::Vector3d& p, int start, int max_steps = 32) const;

private:
  const std::vector<Eigen::Vector3i>& T_;
  /// per triangle: its three corners together (a walk's tests read one triangle's 72 bytes, not nine
  /// entries scattered over V's three columns)
  std::vector<std::array<Eigen::Vector3d, 3>> corners_;
  std::vector<Eigen::Vector3i> across_;  ///< per triangle, per edge k: the triangle across it, -1 on a boundary
  std::vector<int> ring_start_, ring_;   ///< CSR: the triangles around each vertex
  std::vector<Eigen::Vector4d> planes_;  ///< per triangle: unit normal n and offset -n . a (a lower bound on its distance)
};

}  // namespace weave::predict
