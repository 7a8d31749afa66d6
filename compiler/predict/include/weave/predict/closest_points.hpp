// Closest points on a triangle mesh (CGAL's AABB tree behind a plain interface; CGAL stays in closest_points.cpp).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "weave/geom/mesh.hpp"

namespace weave::predict {

/// A triangle mesh prepared for closest-point queries. V: #V x 3 in mm; F: #F x 3 (0-based).
/// Degenerate triangles are skipped. Construction O(F log F); a query about O(log F).
class ClosestPoints {
public:
  explicit ClosestPoints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);
  ~ClosestPoints();
  ClosestPoints(const ClosestPoints&) = delete;
  ClosestPoints& operator=(const ClosestPoints&) = delete;

  bool empty() const;
  /// The point of the mesh nearest to p (mm). Precondition: !empty().
  Eigen::Vector3d closest(const Eigen::Vector3d& p) const;
  /// The same, searching from `hint` (a point of the mesh near the answer, such as the last
  /// answer for a point that moved a little): the same point, found faster.
  Eigen::Vector3d closest(const Eigen::Vector3d& p, const Eigen::Vector3d& hint) const;
  /// The nearest point of the mesh to each row of P (#P x 3), as #P x 3; on every core.
  Eigen::MatrixXd closest(const Eigen::MatrixXd& P) const;
  /// The same with one hint per row (H: #P x 3, points of the mesh); on every core.
  Eigen::MatrixXd closest(const Eigen::MatrixXd& P, const Eigen::MatrixXd& H) const;

  /// The nearest point of the mesh to each row of P, walked from the triangle of that row's last
  /// answer, `triangles[i]` (an id from an earlier call; -1 or a wrong size: none), over the
  /// mesh's adjacency; the tree answers when there is no start, when the walk does not settle
  /// in 32 moves or when its answer is farther than two mean edge lengths (where a local
  /// minimum might not be the global one). `triangles` receives each answer's triangle,
  /// `normals` (if given) its unit normal. For points that moved a little since their last
  /// query: a few triangle tests each instead of a tree search. Deterministic, on every core.
  Eigen::MatrixXd closest_walk(const Eigen::MatrixXd& P, std::vector<int>& triangles, Eigen::MatrixXd* normals = nullptr) const;

  /// Whether the form has a boundary: edges of exactly one of its triangles (zero-area slivers of
  /// three vertices included: they join their neighbours; a face that repeats a vertex does not;
  /// vertices at bit-identical positions, as along a mesh file's texture seam, count as one).
  bool has_boundary() const;
  /// The nearest point of the form's boundary curve (its boundary edges, every loop: the outline and
  /// any hole) to each row of P, as #P x 3. Precondition: has_boundary(). Serial, O(#P x boundary edges).
  Eigen::MatrixXd closest_on_boundary(const Eigen::MatrixXd& P) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace weave::predict
