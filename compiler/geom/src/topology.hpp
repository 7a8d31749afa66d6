// Edge and boundary adjacency of an indexed triangle mesh (internal to weave::geom).
#pragma once

#include <array>
#include <vector>

#include "weave/geom/mesh.hpp"

namespace weave::geom::detail {

/// Undirected edges of F with the faces on each side. Built in O(F log F).
/// edge_faces[e] holds every face using edge e (more than 2 = non-manifold edge).
/// face_edges(f, i) is the edge opposite corner i, i.e. from F(f,(i+1)%3) to F(f,(i+2)%3).
struct Topology {
  std::vector<std::array<int, 2>> edges;         ///< vertex pairs, first < second
  std::vector<std::vector<int>> edge_faces;      ///< faces per edge
  Eigen::MatrixXi face_edges;                    ///< #F x 3
  std::vector<std::vector<int>> vertex_faces;    ///< faces per vertex

  explicit Topology(const Mesh& m);
  bool is_boundary_edge(int e) const { return edge_faces[e].size() == 1; }
  /// The other face across edge e from face f, or -1 on the boundary.
  int opposite_face(int e, int f) const;
  /// Edge index of the vertex pair (a, b), or -1.
  int find_edge(int a, int b) const;

 private:
  std::vector<std::vector<std::pair<int, int>>> vertex_edges_;  ///< (other vertex, edge) per vertex
};

/// Per-vertex flag: the vertex lies on a boundary edge.
std::vector<char> boundary_vertices(const Mesh& m, const Topology& t);

/// Boundary loops as ordered vertex lists, following the face orientation (boundary on the right
/// of the face). Requires a manifold, consistently oriented mesh.
std::vector<std::vector<int>> boundary_loops(const Mesh& m, const Topology& t);

/// Face normal (unit; zero for a degenerate face).
Eigen::Vector3d face_normal(const Mesh& m, int f);

/// Gradient of the piecewise-linear field D inside face f (a vector in the face plane).
Eigen::Vector3d face_gradient(const Mesh& m, const Eigen::VectorXd& D, int f);

/// Mean edge length of the mesh.
double mean_edge_length(const Mesh& m);

/// Closest vertex to p (linear scan).
int nearest_vertex(const Mesh& m, const Eigen::Vector3d& p);

/// Compacts the mesh: drops vertices used by no face, renumbers F.
Mesh remove_unreferenced(const Mesh& m);

}  // namespace weave::geom::detail

namespace weave::geom::detail {

/// Dijkstra over mesh edges from `from` until a vertex with is_target(v) is settled; only
/// vertices with allowed(v) are entered (targets included). Returns the vertex path from
/// `from` to that target, empty when none is reachable. O(V log V).
std::vector<int> shortest_edge_path(const Mesh& m, const Topology& t, int from,
                                    const std::vector<char>& is_target, const std::vector<char>& allowed);

}  // namespace weave::geom::detail
