// The triangle mesh every geometry pass takes and returns: plain Eigen matrices, no CGAL.
#pragma once

#include <Eigen/Core>

namespace weave::geom {

/// An indexed triangle mesh.
/// V: #V x 3 vertex positions in millimetres.
/// F: #F x 3 vertex indices (0-based), counter-clockwise seen from the side the normal points to.
struct Mesh {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;

  int vertices() const { return static_cast<int>(V.rows()); }
  int faces() const { return static_cast<int>(F.rows()); }
  Eigen::Vector3d vertex(int i) const { return V.row(i).transpose(); }
};

}  // namespace weave::geom
