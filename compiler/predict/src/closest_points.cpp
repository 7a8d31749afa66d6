// The one CGAL file of weave::predict: an AABB tree of triangles answering closest-point queries.
#include "weave/predict/closest_points.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <utility>

#include <Eigen/Geometry>

#include "triangle_walk.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::predict {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

}  // namespace

struct ClosestPoints::Impl {
  Eigen::MatrixXd V;
  std::vector<Eigen::Vector3i> faces;     ///< the non-degenerate triangles, as vertex indices
  std::vector<Triangle> triangles;        ///< the same, for the tree (index = triangle id)
  std::vector<Eigen::Vector3d> normals;   ///< their unit normals
  Tree tree;
  std::unique_ptr<TriangleWalk> walk;
  double fallback_mm = 0;  ///< a walked answer farther than this is checked by the tree
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boundary;  ///< the edges of one triangle only (slivers included, coincident vertices one), sorted by their vertices
};

ClosestPoints::ClosestPoints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) : impl_(std::make_unique<Impl>()) {
  impl_->V = V;
  impl_->triangles.reserve(static_cast<std::size_t>(F.rows()));
  auto P = [&](int i) { return K::Point_3(V(i, 0), V(i, 1), V(i, 2)); };
  double edges = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Triangle t(P(F(f, 0)), P(F(f, 1)), P(F(f, 2)));
    if (t.is_degenerate()) continue;
    impl_->triangles.push_back(t);
    impl_->faces.emplace_back(F(f, 0), F(f, 1), F(f, 2));
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(), c = V.row(F(f, 2)).transpose();
    impl_->normals.push_back((b - a).cross(c - a).normalized());
    edges += (b - a).norm() + (c - b).norm() + (a - c).norm();
  }
  if (impl_->triangles.empty()) return;
  // The form's boundary: the edges of exactly one triangle, in a fixed order. A zero-area sliver
  // of three vertices (a T-junction's) counts: it has no closest points, but it joins the faces
  // around it (left out, its sides would open a boundary inside the form). A face that repeats a
  // vertex joins nothing. Vertices at bit-identical positions are one (a mesh file split along a
  // texture seam has copies of the seam's vertices: its sides would be a boundary inside the form).
  std::map<std::array<double, 3>, int> at;
  std::vector<int> same(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)  // (a coordinate that is not finite would break the map's order)
    same[static_cast<std::size_t>(v)] = !V.row(v).allFinite() ? static_cast<int>(v)
                                        : at.try_emplace({V(v, 0), V(v, 1), V(v, 2)}, static_cast<int>(v)).first->second;
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = same[static_cast<std::size_t>(F(f, 0))], b = same[static_cast<std::size_t>(F(f, 1))],
              c = same[static_cast<std::size_t>(F(f, 2))];
    if (a == b || b == c || a == c) continue;
    for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) ++uses[std::minmax(p, q)];
  }
  for (const auto& [e, n] : uses)
    if (n == 1) impl_->boundary.emplace_back(V.row(e.first).transpose(), V.row(e.second).transpose());
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->walk = std::make_unique<TriangleWalk>(impl_->V, impl_->faces);
  // Two mean edge lengths: nearer than that the walk's local minimum is the tree's answer on
  // any form whose radius of curvature and sheet distance are a few edges or more.
  impl_->fallback_mm = 2 * edges / (3.0 * static_cast<double>(impl_->faces.size()));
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
// number of cores. Every batch runs isolated: a thread waiting for its batch's last rows takes no
// other work meanwhile (the prediction solves its free shape and flat control beside the fabric
// on the form; without isolation the thread laying the fabric could pick a whole solve up here).
namespace {

template <typename Body>
void for_rows(Eigen::Index rows, Eigen::Index grain, const Body& body) {
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, rows, static_cast<std::size_t>(grain)),
                      [&](const tbb::blocked_range<Eigen::Index>& r) {
                        for (Eigen::Index i = r.begin(); i != r.end(); ++i) body(i);
                      });
  });
}

}  // namespace

Eigen::MatrixXd ClosestPoints::closest(const Eigen::MatrixXd& P) const {
  Eigen::MatrixXd C(P.rows(), 3);
  for_rows(P.rows(), 256, [&](Eigen::Index i) { C.row(i) = closest(Eigen::Vector3d(P.row(i).transpose())).transpose(); });
  return C;
}

Eigen::MatrixXd ClosestPoints::closest(const Eigen::MatrixXd& P, const Eigen::MatrixXd& H) const {
  Eigen::MatrixXd C(P.rows(), 3);
  for_rows(P.rows(), 256, [&](Eigen::Index i) {
    C.row(i) = closest(Eigen::Vector3d(P.row(i).transpose()), Eigen::Vector3d(H.row(i).transpose())).transpose();
  });
  return C;
}

Eigen::MatrixXd ClosestPoints::closest_walk(const Eigen::MatrixXd& P, std::vector<int>& triangles,
                                            Eigen::MatrixXd* normals) const {
  const auto n = static_cast<std::size_t>(P.rows());
  if (triangles.size() != n) triangles.assign(n, -1);
  Eigen::MatrixXd C(P.rows(), 3);
  if (normals) normals->resize(P.rows(), 3);
  const double fallback2 = impl_->fallback_mm * impl_->fallback_mm;
  for_rows(P.rows(), 512, [&](Eigen::Index i) {
    const Eigen::Vector3d p = P.row(i).transpose();
    int& t = triangles[static_cast<std::size_t>(i)];
    TriangleWalk::Result w;
    if (t >= 0 && t < static_cast<int>(impl_->faces.size())) w = impl_->walk->walk(p, t);
    const K::Point_3 q(p.x(), p.y(), p.z());
    if (w.triangle < 0) {
      const auto [c, id] = impl_->tree.closest_point_and_primitive(q);
      w = {Eigen::Vector3d(c.x(), c.y(), c.z()), static_cast<int>(id - impl_->triangles.cbegin())};
    } else if ((w.point - p).squaredNorm() > fallback2) {
      // The walk's answer is the tree's first bound (its traversal keeps only strictly nearer
      // points: the same answer), instead of the nearest triangle corner its k-d tree would search
      // for. Kept, it is projected again as the tree projects, so the bits are the tree's.
      const auto hint = impl_->triangles.cbegin() + w.triangle;
      auto [c, id] = impl_->tree.closest_point_and_primitive(q, {K::Point_3(w.point.x(), w.point.y(), w.point.z()), hint});
      if (id == hint) c = K().construct_projected_point_3_object()(*hint, q);
      w = {Eigen::Vector3d(c.x(), c.y(), c.z()), static_cast<int>(id - impl_->triangles.cbegin())};
    }
    t = w.triangle;
    C.row(i) = w.point.transpose();
    if (normals) normals->row(i) = impl_->normals[static_cast<std::size_t>(t)].transpose();
  });
  return C;
}

bool ClosestPoints::has_boundary() const { return !impl_->boundary.empty(); }

Eigen::MatrixXd ClosestPoints::closest_on_boundary(const Eigen::MatrixXd& P) const {
  WEAVE_ASSERT(has_boundary(), "closest_on_boundary needs a form with a boundary");
  Eigen::MatrixXd C(P.rows(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3d p = P.row(i).transpose();
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d at = impl_->boundary.front().first;
    for (const auto& [a, b] : impl_->boundary) {
      const Eigen::Vector3d d = b - a;
      const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
      const Eigen::Vector3d q = a + t * d;
      if (const double dist = (p - q).squaredNorm(); dist < best) {
        best = dist;
        at = q;
      }
    }
    C.row(i) = at.transpose();
  }
  return C;
}

}  // namespace weave::predict
