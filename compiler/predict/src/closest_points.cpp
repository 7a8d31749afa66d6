// The one CGAL file of weave::predict: an AABB tree of triangles answering closest-point queries.
#include "weave/predict/closest_points.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace weave::predict {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

}  // namespace

struct ClosestPoints::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
};

ClosestPoints::ClosestPoints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(static_cast<std::size_t>(F.rows()));
  auto P = [&](int i) { return K::Point_3(V(i, 0), V(i, 1), V(i, 2)); };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Triangle t(P(F(f, 0)), P(F(f, 1)), P(F(f, 2)));
    if (!t.is_degenerate()) impl_->triangles.push_back(t);
  }
  if (impl_->triangles.empty()) return;
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

ClosestPoints::~ClosestPoints() = default;

bool ClosestPoints::empty() const { return impl_->triangles.empty(); }

Eigen::Vector3d ClosestPoints::closest(const Eigen::Vector3d& p) const {
  const K::Point_3 c = impl_->tree.closest_point(K::Point_3(p.x(), p.y(), p.z()));
  return {c.x(), c.y(), c.z()};
}

Eigen::Vector3d ClosestPoints::closest(const Eigen::Vector3d& p, const Eigen::Vector3d& hint) const {
  const K::Point_3 c =
      impl_->tree.closest_point(K::Point_3(p.x(), p.y(), p.z()), K::Point_3(hint.x(), hint.y(), hint.z()));
  return {c.x(), c.y(), c.z()};
}

// Queries are independent (each row's answer depends on that row alone): the same bits on any
// number of cores.
Eigen::MatrixXd ClosestPoints::closest(const Eigen::MatrixXd& P) const {
  Eigen::MatrixXd C(P.rows(), 3);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, P.rows(), 256), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) C.row(i) = closest(Eigen::Vector3d(P.row(i).transpose())).transpose();
  });
  return C;
}

Eigen::MatrixXd ClosestPoints::closest(const Eigen::MatrixXd& P, const Eigen::MatrixXd& H, Eigen::MatrixXd* normals) const {
  Eigen::MatrixXd C(P.rows(), 3);
  if (normals) normals->resize(P.rows(), 3);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, P.rows(), 256), [&](const tbb::blocked_range<Eigen::Index>& r) {
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) {
      const K::Point_3 p(P(i, 0), P(i, 1), P(i, 2));
      if (!normals) {
        C.row(i) = closest(Eigen::Vector3d(P.row(i).transpose()), Eigen::Vector3d(H.row(i).transpose())).transpose();
        continue;
      }
      // The hinted query takes the hint's primitive too: start from the KD tree's instead.
      const auto [c, id] = impl_->tree.closest_point_and_primitive(p);
      C.row(i) << c.x(), c.y(), c.z();
      {
        const K::Vector_3 n = id->supporting_plane().orthogonal_vector();
        normals->row(i) = Eigen::RowVector3d(n.x(), n.y(), n.z()).normalized();
      }
    }
  });
  return C;
}

}  // namespace weave::predict
