// Edge and boundary adjacency of an indexed triangle mesh (internal to weave::geom).
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "weave/geom/mesh.hpp"

namespace weave::geom::detail {

/// Compressed rows of ints: row i is items[start[i] .. start[i+1]).
class Csr {
 public:
  std::vector<int> start{0}, items;
  std::span<const int> operator[](std::size_t i) const {
    return {items.data() + start[i], static_cast<std::size_t>(start[i + 1] - start[i])};
  }
  std::size_t size() const { return start.size() - 1; }
  struct iterator {
    const Csr* c;
    std::size_t i;
    std::span<const int> operator*() const { return (*c)[i]; }
    iterator& operator++() { return ++i, *this; }
    bool operator!=(const iterator& o) const { return i != o.i; }
  };
  iterator begin() const { return {this, 0}; }
  iterator end() const { return {this, size()}; }
  /// Rows from (row, item) pairs, in O(n + rows).
  static Csr from_pairs(std::size_t rows, const std::vector<std::pair<int, int>>& pairs);
};

/// Faces per vertex of m, each row in increasing face order (Topology::vertex_faces without the
/// rest of the adjacency), O(F); past 20000 faces its two halves on both cores.
Csr vertex_face_rows(const Mesh& m);

/// The face other than f that holds both a and b (the face across edge ab), or -1: a search of a's
/// row of `vertex_faces` (a manifold edge has at most one such face).
int face_across(const Mesh& m, const Csr& vertex_faces, int f, int a, int b);

/// Undirected edges of F with the faces on each side. Built in O(F) (bucket sort by lower vertex).
/// edge_faces[e] holds every face using edge e (more than 2 = non-manifold edge).
/// face_edges(f, i) is the edge opposite corner i, i.e. from F(f,(i+1)%3) to F(f,(i+2)%3).
struct Topology {
  std::vector<std::array<int, 2>> edges;  ///< vertex pairs, first < second
  Csr edge_faces;                         ///< faces per edge
  Eigen::MatrixXi face_edges;             ///< #F x 3
  Csr vertex_faces;                       ///< faces per vertex
  Csr vertex_edges;                       ///< edges per vertex

  explicit Topology(const Mesh& m);
  /// The topology of `fine`, the 1-to-4 midpoint subdivision of `coarse` (coarse vertices keep
  /// their ids, the midpoint of coarse edge e is vertex #V + e, coarse face f becomes faces 4f ..
  /// 4f + 3: corner a, corner b, corner c, centre), derived from the coarse topology `t` in O(F)
  /// without sorting: the same members, in the same order, as Topology(fine).
  static Topology of_subdivision(const Mesh& coarse, const Topology& t, const Mesh& fine);
  bool is_boundary_edge(int e) const { return edge_faces[static_cast<std::size_t>(e)].size() == 1; }
  /// The other face across edge e from face f, or -1 on the boundary.
  int opposite_face(int e, int f) const;
  /// Edge index of the vertex pair (a, b) in any order, or -1.
  int find_edge(int a, int b) const;
  /// The vertices joined to v by an edge.
  template <class Fn>
  void for_each_neighbour(int v, Fn&& fn) const {
    for (int e : vertex_edges[static_cast<std::size_t>(v)]) fn(edges[static_cast<std::size_t>(e)][0] == v ? edges[static_cast<std::size_t>(e)][1] : edges[static_cast<std::size_t>(e)][0]);
  }

 private:
  Topology() = default;
  /// vertex_faces and vertex_edges from F and `edges`.
  void vertex_rows(const Mesh& m);
};

/// The topology of m, shared: the passes that follow one another on the same mesh (check, the
/// source's plane cut, field, extrema, isocurves) build it once. The last four meshes' topologies are
/// kept (with a copy of their F; the older ones only while the four have at most 400k faces together)
/// and returned again while a mesh's vertex count and F are unchanged (an O(F) comparison against an
/// O(F log F) build): `source = auto`'s finalists, on parallel threads, each keep theirs.
/// Thread-safe; the pointer stays valid after a later call.
std::shared_ptr<const Topology> shared_topology(const Mesh& m);

/// Lets go of the topologies shared_topology keeps (the pointers it returned stay valid). Thread-safe.
void forget_shared_topologies();

/// The 1-to-4 midpoint subdivision of m (the same polyhedral surface, edges halved) as the
/// field's Richardson levels number it: m's vertices keep their ids, the midpoint of edge e of
/// t (m's adjacency) is vertex #V + e, face f becomes 4f (corner a: a, mid ab, mid ca),
/// 4f + 1 (corner b), 4f + 2 (corner c) and 4f + 3 (the centre: mid bc, mid ca, mid ab). O(F).
Mesh midpoint_subdivision(const Mesh& m, const Topology& t);

/// vertex_face_rows(midpoint_subdivision(m, t)), derived from t without a counting pass over the
/// fine faces, on both cores: a vertex of m keeps its faces' corner children (4f + its corner),
/// the midpoint of edge e has, per face on e, the two corner children at e's ends and the centre.
/// The same rows in the same order. O(F).
Csr vertex_face_rows_of_subdivision(const Mesh& m, const Topology& t);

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
