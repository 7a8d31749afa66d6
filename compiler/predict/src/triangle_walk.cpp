// A walk over triangle adjacency to the nearest point: the cheap path of ClosestPoints' hinted queries.
#include "triangle_walk.hpp"

#include <algorithm>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

namespace weave::predict {

OnTriangle closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, 0, -1};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, 1, -1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + (d1 / (d1 - d3)) * ab, -1, 0};
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, 2, -1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + (d2 / (d2 - d6)) * ac, -1, 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), -1, 1};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), -1, -1};
}

TriangleWalk::TriangleWalk(const Eigen::MatrixXd& V, const std::vector<Eigen::Vector3i>& T) : T_(T) {
  const auto nt = static_cast<int>(T.size());
  across_.assign(T.size(), Eigen::Vector3i::Constant(-1));
  // Edges by their sorted vertex pair (one sort of the triangles' sides, not a map: the fabric's
  // own coverage query builds this for 70 000 triangles); an edge with more than two triangles is
  // left unlinked (the walk then reaches the others through the vertex rings).
  struct Side {
    int u, v, t, k;
  };
  std::vector<Side> sides;
  sides.reserve(3 * T.size());
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = T[static_cast<std::size_t>(t)][k], b = T[static_cast<std::size_t>(t)][(k + 1) % 3];
      sides.push_back({std::min(a, b), std::max(a, b), t, k});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return std::tie(x.u, x.v, x.t, x.k) < std::tie(y.u, y.v, y.t, y.k);
  });
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t end = i + 1;
    while (end < sides.size() && sides[end].u == sides[i].u && sides[end].v == sides[i].v) ++end;
    if (end - i == 2) {
      across_[static_cast<std::size_t>(sides[i].t)][sides[i].k] = sides[i + 1].t;
      across_[static_cast<std::size_t>(sides[i + 1].t)][sides[i + 1].k] = sides[i].t;
    }
    i = end;
  }
  planes_.resize(T.size());
  corners_.resize(T.size());
  for (std::size_t t = 0; t < T.size(); ++t) {
    const Eigen::Vector3d a = V.row(T[t][0]).transpose(), b = V.row(T[t][1]).transpose(), c = V.row(T[t][2]).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    planes_[t] << n, -n.dot(a);
    corners_[t] = {a, b, c};
  }
  ring_start_.assign(static_cast<std::size_t>(V.rows()) + 1, 0);
  for (const Eigen::Vector3i& t : T)
    for (int k = 0; k < 3; ++k) ++ring_start_[static_cast<std::size_t>(t[k]) + 1];
  for (std::size_t i = 1; i < ring_start_.size(); ++i) ring_start_[i] += ring_start_[i - 1];
  ring_.resize(static_cast<std::size_t>(ring_start_.back()));
  std::vector<int> fill(ring_start_.begin(), ring_start_.end() - 1);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) ring_[static_cast<std::size_t>(fill[static_cast<std::size_t>(T[static_cast<std::size_t>(t)][k])]++)] = t;
}

TriangleWalk::Result TriangleWalk::walk(const Eigen::Vector3d& p, int start, int max_steps) const {
  auto on = [&](int t) {
    const auto& [a, b, c] = corners_[static_cast<std::size_t>(t)];
    return closest_on_triangle(p, a, b, c);
  };
  int t = start;
  OnTriangle here = on(t);
  double d = (here.point - p).squaredNorm();
  for (int step = 0; step < max_steps; ++step) {
    int next = -1;
    OnTriangle next_on;
    double next_d = d;
    auto consider = [&](int u) {
      if (u < 0 || u == t) return;
      // A triangle is no nearer than its plane: when the plane is not nearer than the best so
      // far, its nearest point cannot be strictly nearer (most neighbours of a point lying on
      // the form are cut here, before the full test).
      const Eigen::Vector4d& e = planes_[static_cast<std::size_t>(u)];
      const double h = e.head<3>().dot(p) + e[3];
      if (h * h >= next_d) return;
      const OnTriangle o = on(u);
      const double du = (o.point - p).squaredNorm();
      if (du < next_d) {  // strictly nearer: the walk cannot cycle
        next = u;
        next_on = o;
        next_d = du;
      }
    };
    auto ring = [&](int corner) {
      const int v = T_[static_cast<std::size_t>(t)][corner];
      for (int i = ring_start_[static_cast<std::size_t>(v)]; i < ring_start_[static_cast<std::size_t>(v) + 1]; ++i)
        consider(ring_[static_cast<std::size_t>(i)]);
    };
    // On a corner: every triangle around it. On an edge: the triangles around its ends (on the
    // concave side of a crease the one across the edge is not the only one that can be nearer).
    // Inside: the three across the edges (on the concave side the prisms of neighbours overlap).
    if (here.vertex >= 0) {
      ring(here.vertex);
    } else if (here.edge >= 0) {
      ring(here.edge);
      ring((here.edge + 1) % 3);
    } else {
      for (int k = 0; k < 3; ++k) consider(across_[static_cast<std::size_t>(t)][k]);
    }
    if (next < 0) return {here.point, t};
    t = next;
    here = next_on;
    d = next_d;
  }
  return {here.point, -1};
}

}  // namespace weave::predict
