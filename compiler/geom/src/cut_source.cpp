// Source embedding: exact plane sections, snapped polylines, boundary arcs and points.
#include "weave/geom/cut_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <Eigen/Geometry>

#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "format_mm.hpp"
#include "topology.hpp"

namespace weave::geom {
namespace {

using diag::Diagnostic;
using diag::Severity;
using diag::UserError;

Eigen::Vector3d vec(const Point3& p) { return {p[0], p[1], p[2]}; }

// How far a source point may lie from the surface and still be snapped to it: 1 % of the
// bounding box's diagonal, or twice the mean edge length on a coarse mesh.
double on_surface_tolerance(const Mesh& m) {
  if (m.vertices() == 0) return 0;
  Eigen::Vector3d lo = m.vertex(0), hi = lo;
  for (int v = 1; v < m.vertices(); ++v) {
    lo = lo.cwiseMin(m.vertex(v));
    hi = hi.cwiseMax(m.vertex(v));
  }
  double edges = 0;
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) edges += (m.vertex(m.F(f, i)) - m.vertex(m.F(f, (i + 1) % 3))).norm();
  const double mean_edge = m.faces() > 0 ? edges / (3.0 * m.faces()) : 0;
  return std::max(0.01 * (hi - lo).norm(), 2 * mean_edge);
}

// `p` snaps to vertex `v`; a point farther than the tolerance from it is a located error
// naming the distance and the nearest point, never a silent snap.
void require_near(const Mesh& m, const Point3& p, int v, const SourceSpec& s, const char* what,
                  const char* nearest = "surface point") {
  const double d = (m.vertex(v) - vec(p)).norm();
  const double tol = on_surface_tolerance(m);
  if (d <= tol) return;
  throw UserError(Diagnostic::at(
      Severity::error, s.where,
      fmt::format("{} {} mm is {} mm from the surface (the nearest {} is {} mm); a source point must lie on the "
                  "surface, within {} mm",
                  what, detail::at(p), detail::mm(d), nearest, detail::at(m.vertex(v)), detail::mm(tol))));
}

// Splits `m` along the zero set of the per-vertex linear function f (exact crossings on edges),
// returns the refined mesh and f on it (0 on inserted vertices). `moved` (vertex, position) replaces
// those vertices' positions (a plane source's snapped vertices: no copy of the whole mesh to move
// them in). Over fixed chunks of edges and faces on both cores, each chunk's vertices and faces
// placed after the earlier chunks': the same mesh as one loop over them.
std::pair<Mesh, Eigen::VectorXd> cut_zero_set(const Mesh& m, Eigen::VectorXd f,
                                              const std::vector<std::pair<int, Eigen::RowVector3d>>& moved = {}) {
  const auto shared = detail::shared_topology(m);
  const detail::Topology& t = *shared;
  const int nv = m.vertices();
  const auto ne = t.edges.size();
  auto crosses = [&](std::size_t e) {
    const double fa = f[t.edges[e][0]], fb = f[t.edges[e][1]];
    return (fa < 0 && fb > 0) || (fa > 0 && fb < 0);
  };
  const std::size_t chunks = std::clamp<std::size_t>(ne / 65536, 1, 32);
  auto bounds = [&](std::size_t n, std::size_t ch) {
    return std::pair{n * ch / chunks, n * (ch + 1) / chunks};
  };
  // The crossings counted first, so that the vertices go straight into the output (no second copy).
  std::vector<int> first_vertex(chunks + 1, 0);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
    int n = 0;
    for (auto [e0, e1] = bounds(ne, ch); e0 < e1; ++e0) n += crosses(e0);
    first_vertex[ch + 1] = n;
  });
  first_vertex[0] = nv;
  for (std::size_t ch = 0; ch < chunks; ++ch) first_vertex[ch + 1] += first_vertex[ch];
  const int crossings = first_vertex[chunks] - nv;
  Mesh out;
  out.V.resize(nv + crossings, 3);
  out.V.topRows(nv) = m.V;
  for (const auto& [v, p] : moved) out.V.row(v) = p;
  auto vertex = [&](int v) -> Eigen::Vector3d { return out.V.row(v).transpose(); };
  std::vector<double> fv(static_cast<std::size_t>(nv + crossings), 0.0);
  std::copy(f.data(), f.data() + f.size(), fv.begin());
  std::vector<int> edge_vertex(ne, -1);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
    int next = first_vertex[ch];
    for (auto [e, e1] = bounds(ne, ch); e < e1; ++e) {
      if (!crosses(e)) continue;
      const int a = t.edges[e][0], b = t.edges[e][1];
      const double fa = fv[static_cast<std::size_t>(a)], fb = fv[static_cast<std::size_t>(b)];
      const double s = fa / (fa - fb);
      const Eigen::Vector3d p = (1 - s) * vertex(a) + s * vertex(b);
      out.V.row(next) = p.transpose();
      edge_vertex[e] = next++;
    }
  });
  // A face with its crossings is a polygon of at most 5 corners, kept on the stack (no allocation
  // per face); its two sides have at most 4.
  struct Poly {
    std::array<int, 5> v{};
    std::size_t n = 0;
    std::size_t size() const { return n; }
    int operator[](std::size_t i) const { return v[i]; }
    void push_back(int x) { v[n++] = x; }
  };
  auto tri = [&](const Poly& poly, std::vector<Eigen::Vector3i>& F) {
    if (poly.size() == 3) {
      F.emplace_back(poly[0], poly[1], poly[2]);
    } else if (poly.size() == 4) {  // shorter diagonal
      const double d02 = (vertex(poly[0]) - vertex(poly[2])).squaredNorm();
      const double d13 = (vertex(poly[1]) - vertex(poly[3])).squaredNorm();
      if (d02 <= d13) {
        F.emplace_back(poly[0], poly[1], poly[2]);
        F.emplace_back(poly[0], poly[2], poly[3]);
      } else {
        F.emplace_back(poly[0], poly[1], poly[3]);
        F.emplace_back(poly[1], poly[2], poly[3]);
      }
    } else {
      WEAVE_ASSERT(false, "plane cut produced a polygon with more than 4 corners");
    }
  };
  const auto nf = static_cast<std::size_t>(m.faces());
  std::vector<std::vector<Eigen::Vector3i>> faces(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
    auto [f0, f1] = bounds(nf, ch);
    std::vector<Eigen::Vector3i>& F = faces[ch];
    F.reserve((f1 - f0) + (f1 - f0) / 8);
    for (auto fc = static_cast<int>(f0); fc < static_cast<int>(f1); ++fc) {
      Poly poly;
      for (int i = 0; i < 3; ++i) {
        poly.push_back(m.F(fc, i));
        int e = t.face_edges(fc, (i + 2) % 3);  // edge from corner i to corner i+1
        if (edge_vertex[static_cast<std::size_t>(e)] >= 0) poly.push_back(edge_vertex[static_cast<std::size_t>(e)]);
      }
      if (poly.size() == 3) {
        tri(poly, F);
        continue;
      }
      std::array<std::size_t, 5> zeros{};
      std::size_t nz = 0;
      for (std::size_t i = 0; i < poly.size(); ++i)
        if (fv[static_cast<std::size_t>(poly[i])] == 0.0 && nz < zeros.size()) zeros[nz++] = i;
      WEAVE_ASSERT(nz == 2, "a face crossed by a plane has two points on it");
      const std::size_t i = zeros[0], j = zeros[1];
      Poly p1, p2;  // poly[i..j] and poly[j..end) + poly[0..i]
      for (std::size_t k = i; k <= j; ++k) p1.push_back(poly[k]);
      for (std::size_t k = j; k < poly.size(); ++k) p2.push_back(poly[k]);
      for (std::size_t k = 0; k <= i; ++k) p2.push_back(poly[k]);
      WEAVE_ASSERT(p1.size() <= 4 && p2.size() <= 4, "plane cut produced a polygon with more than 4 corners");
      tri(p1, F);
      tri(p2, F);
    }
  });
  std::vector<int>().swap(edge_vertex);
  std::vector<Eigen::Index> first_face(chunks + 1, 0);
  for (std::size_t ch = 0; ch < chunks; ++ch) first_face[ch + 1] = first_face[ch] + static_cast<Eigen::Index>(faces[ch].size());
  out.F.resize(first_face[chunks], 3);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
    for (std::size_t i = 0; i < faces[ch].size(); ++i) out.F.row(first_face[ch] + static_cast<Eigen::Index>(i)) = faces[ch][i].transpose();
    std::vector<Eigen::Vector3i>().swap(faces[ch]);
  });
  Eigen::VectorXd fo = Eigen::Map<Eigen::VectorXd>(fv.data(), static_cast<Eigen::Index>(fv.size()));
  return {std::move(out), std::move(fo)};
}

// Moves the vertices within 1e-3 of a mean edge of the plane (unit normal n through p) onto it
// (no slivers) and returns the signed distances to the plane, exactly 0 for those.
Eigen::VectorXd snap_to_plane(Mesh& m, const Eigen::Vector3d& n, const Eigen::Vector3d& p, double mean_edge) {
  const double eps = 1e-3 * mean_edge;
  Eigen::VectorXd f(m.vertices());
  for (int v = 0; v < m.vertices(); ++v) {
    f[v] = n.dot(m.vertex(v) - p);
    if (std::abs(f[v]) < eps) {
      m.V.row(v) -= f[v] * n.transpose();
      f[v] = 0;
    }
  }
  return f;
}

Eigen::Vector3d plane_normal(const SourceSpec& s) {
  Eigen::Vector3d n = vec(s.normal);
  if (!(n.norm() > 0))
    throw UserError(Diagnostic::at(Severity::error, s.where, "source plane: `normal` must not be the zero vector"));
  return n.normalized();
}

// The signed distances of m's vertices to the plane (unit normal n through p), on both cores.
Eigen::VectorXd plane_distances(const Mesh& m, const Eigen::Vector3d& n, const Eigen::Vector3d& p) {
  Eigen::VectorXd f(m.vertices());
  tbb::parallel_for(tbb::blocked_range<int>(0, m.vertices(), 16384), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) f[v] = n.dot(m.vertex(v) - p);
  });
  return f;
}

// The plane cut from the vertices' distances `f` to it (snap_to_plane's, before the snap): the
// vertices within 1e-3 of a mean edge move onto the plane in the cut mesh only (m is not copied).
SourceCut plane_cut(const Mesh& m, const SourceSpec& s, const Eigen::Vector3d& n, Eigen::VectorXd f, double mean_edge) {
  const double eps = 1e-3 * mean_edge;
  std::vector<std::pair<int, Eigen::RowVector3d>> moved;
  for (int v = 0; v < m.vertices(); ++v)
    if (std::abs(f[v]) < eps) {
      Eigen::RowVector3d row = m.V.row(v);
      row -= f[v] * n.transpose();
      moved.emplace_back(v, row);
      f[v] = 0;
    }
  if (f.maxCoeff() < 0 || f.minCoeff() > 0)
    throw UserError(Diagnostic::at(Severity::error, s.where,
        fmt::format("source plane does not meet the surface: the surface lies {} mm to {} mm from it along the normal; "
                    "move `point` inside the surface", detail::mm(f.minCoeff()), detail::mm(f.maxCoeff()))));
  auto [cut, fc] = cut_zero_set(m, std::move(f), moved);
  SourceCut out;
  out.mesh = std::move(cut);
  out.side.resize(static_cast<std::size_t>(out.mesh.vertices()));
  bool pos = false, neg = false;
  for (int v = 0; v < out.mesh.vertices(); ++v) {
    int sd = fc[v] > 0 ? 1 : fc[v] < 0 ? -1 : 0;
    out.side[static_cast<std::size_t>(v)] = sd;
    if (sd == 0) out.source.push_back(v);
    pos |= sd > 0;
    neg |= sd < 0;
  }
  out.is_signed = pos && neg;
  return out;
}

SourceCut plane_source(const Mesh& m, const SourceSpec& s, double mean_edge) {
  const Eigen::Vector3d n = plane_normal(s);
  return plane_cut(m, s, n, plane_distances(m, n, vec(s.point)), mean_edge);
}

// Sides of a curve made of mesh edges: faces flood-filled without crossing the curve.
void sides_of_curve(SourceCut& out, const std::vector<int>& curve) {
  const Mesh& m = out.mesh;
  const auto shared = detail::shared_topology(m);
  const detail::Topology& t = *shared;
  std::vector<char> on_curve_edge(t.edges.size(), 0);
  for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
    int e = t.find_edge(std::min(curve[i], curve[i + 1]), std::max(curve[i], curve[i + 1]));
    if (e >= 0) on_curve_edge[static_cast<std::size_t>(e)] = 1;
  }
  std::vector<int> region(static_cast<std::size_t>(m.faces()), -1);
  int regions = 0;
  for (int s = 0; s < m.faces(); ++s) {
    if (region[static_cast<std::size_t>(s)] >= 0) continue;
    std::vector<int> stack{s};
    region[static_cast<std::size_t>(s)] = regions;
    while (!stack.empty()) {
      int f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        int e = t.face_edges(f, i);
        if (on_curve_edge[static_cast<std::size_t>(e)]) continue;
        int g = t.opposite_face(e, f);
        if (g >= 0 && region[static_cast<std::size_t>(g)] < 0) {
          region[static_cast<std::size_t>(g)] = regions;
          stack.push_back(g);
        }
      }
    }
    ++regions;
  }
  out.side.assign(static_cast<std::size_t>(m.vertices()), 1);
  out.is_signed = false;
  if (regions == 2 && curve.size() >= 2) {
    // The face using curve[0] -> curve[1] in its own orientation lies to the left: negative.
    int left = -1;
    int e = t.find_edge(std::min(curve[0], curve[1]), std::max(curve[0], curve[1]));
    for (int f : t.edge_faces[static_cast<std::size_t>(e)])
      for (int i = 0; i < 3; ++i)
        if (m.F(f, i) == curve[0] && m.F(f, (i + 1) % 3) == curve[1]) left = region[static_cast<std::size_t>(f)];
    if (left >= 0) {
      out.is_signed = true;
      for (int f = 0; f < m.faces(); ++f)
        for (int i = 0; i < 3; ++i) out.side[static_cast<std::size_t>(m.F(f, i))] = region[static_cast<std::size_t>(f)] == left ? -1 : 1;
    }
  }
  for (int v : curve) out.side[static_cast<std::size_t>(v)] = 0;
  out.source = curve;
  std::sort(out.source.begin(), out.source.end());
  out.source.erase(std::unique(out.source.begin(), out.source.end()), out.source.end());
}

Eigen::Vector3d vertex_normal(const Mesh& m, const detail::Topology& t, int v) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int f : t.vertex_faces[static_cast<std::size_t>(v)]) {
    Eigen::Vector3d a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), c = m.vertex(m.F(f, 2));
    n += (b - a).cross(c - a);
  }
  return n.normalized();
}

// Each segment between snapped points is embedded as the normal section through both: the
// mesh is cut (exactly, as for a plane source) by the plane through the two points that
// contains their mean normal, and the segment follows the section's edges. A normal section
// is a geodesic on planes, cylinders along rulings and spheres, and close to one elsewhere.
SourceCut polyline_source(const Mesh& m, const SourceSpec& s) {
  if (s.points.size() < 2)
    throw UserError(Diagnostic::at(Severity::error, s.where, "source polyline needs at least two points"));
  Mesh cur = m;
  std::vector<int> curve;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    int v = detail::nearest_vertex(cur, vec(s.points[i]));
    require_near(cur, s.points[i], v, s, "source polyline point");
    if (curve.empty() || v == curve.back()) {
      if (curve.empty()) curve.push_back(v);
      continue;
    }
    const int u = curve.back();
    std::vector<int> path;
    {
      detail::Topology t(cur);
      const Eigen::Vector3d a = cur.vertex(u), b = cur.vertex(v);
      Eigen::Vector3d pn = (b - a).cross(vertex_normal(cur, t, u) + vertex_normal(cur, t, v));
      if (pn.norm() > 1e-12 * (b - a).norm()) {
        pn.normalize();
        Mesh snapped = cur;
        Eigen::VectorXd f = snap_to_plane(snapped, pn, a, detail::mean_edge_length(snapped));
        f[u] = f[v] = 0;
        auto [cut, fc] = cut_zero_set(snapped, f);
        detail::Topology tc(cut);
        std::vector<char> on(static_cast<std::size_t>(cut.vertices())), target(on.size(), 0);
        for (int w = 0; w < cut.vertices(); ++w) on[static_cast<std::size_t>(w)] = fc[w] == 0;
        target[static_cast<std::size_t>(v)] = 1;
        path = detail::shortest_edge_path(cut, tc, u, target, on);
        if (!path.empty()) cur = std::move(cut);
      }
      if (path.empty()) {  // the section does not join them: shortest path over edges
        std::vector<char> all(static_cast<std::size_t>(cur.vertices()), 1), target(all.size(), 0);
        target[static_cast<std::size_t>(v)] = 1;
        path = detail::shortest_edge_path(cur, t, u, target, all);
      }
    }
    WEAVE_ASSERT(!path.empty(), "a connected surface has a path between any two vertices");
    curve.insert(curve.end(), path.begin() + 1, path.end());
  }
  if (curve.size() < 2)
    throw UserError(Diagnostic::at(Severity::error, s.where, "source polyline: all points snap to the same mesh vertex"));
  {  // a later section may have split an earlier segment's edge: rejoin over the new vertex
    detail::Topology t(cur);
    std::vector<char> all(static_cast<std::size_t>(cur.vertices()), 1);
    std::vector<int> joined{curve[0]};
    for (std::size_t i = 1; i < curve.size(); ++i) {
      if (t.find_edge(joined.back(), curve[i]) < 0) {
        std::vector<char> target(all.size(), 0);
        target[static_cast<std::size_t>(curve[i])] = 1;
        auto path = detail::shortest_edge_path(cur, t, joined.back(), target, all);
        if (path.size() > 2) joined.insert(joined.end(), path.begin() + 1, path.end() - 1);
      }
      joined.push_back(curve[i]);
    }
    curve = std::move(joined);
  }
  SourceCut out;
  out.mesh = std::move(cur);
  sides_of_curve(out, curve);
  return out;
}

SourceCut boundary_source(const Mesh& m, const SourceSpec& s) {
  if (s.points.size() != 2)
    throw UserError(Diagnostic::at(Severity::error, s.where, "source boundary(from, to) needs two points"));
  detail::Topology t(m);
  auto loops = detail::boundary_loops(m, t);
  WEAVE_ASSERT(loops.size() == 1, "checked surface has one boundary loop");
  const auto& loop = loops[0];
  auto nearest = [&](const Point3& p) {
    std::size_t best = 0;
    double bd = 1e300;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      double d = (m.vertex(loop[i]) - vec(p)).squaredNorm();
      if (d < bd) bd = d, best = i;
    }
    return best;
  };
  std::size_t a = nearest(s.points[0]), b = nearest(s.points[1]);
  require_near(m, s.points[0], loop[a], s, "source boundary point `from`", "boundary point");
  require_near(m, s.points[1], loop[b], s, "source boundary point `to`", "boundary point");
  // Of the two arcs between a and b, the shorter one.
  auto arc_length = [&](std::size_t from, std::size_t to) {
    double len = 0;
    for (std::size_t i = from; i != to; i = (i + 1) % loop.size()) len += (m.vertex(loop[(i + 1) % loop.size()]) - m.vertex(loop[i])).norm();
    return len;
  };
  if (arc_length(b, a) < arc_length(a, b)) std::swap(a, b);
  SourceCut out;
  out.mesh = m;
  out.side.assign(static_cast<std::size_t>(m.vertices()), 1);
  for (std::size_t i = a;; i = (i + 1) % loop.size()) {
    out.source.push_back(loop[i]);
    out.side[static_cast<std::size_t>(loop[i])] = 0;
    if (i == b) break;
  }
  return out;
}

}  // namespace

SourceCut cut_source(const Mesh& m, const SourceSpec& s) {
  if (s.kind != SourceKind::plane) return detail::cut_source(m, s, 0.0);
  // The mean edge (one serial sum: its order fixes its bits) and the distances to the plane, which
  // do not need it, at once.
  const Eigen::Vector3d n = plane_normal(s);
  double mean_edge = 0;
  Eigen::VectorXd f;
  tbb::parallel_invoke([&] { mean_edge = detail::mean_edge_length(m); }, [&] { f = plane_distances(m, n, vec(s.point)); });
  return plane_cut(m, s, n, std::move(f), mean_edge);
}

SourceCut detail::cut_source(const Mesh& m, const SourceSpec& s, double mean_edge) {
  switch (s.kind) {
    case SourceKind::plane: return plane_source(m, s, mean_edge);
    case SourceKind::polyline: return polyline_source(m, s);
    case SourceKind::boundary: return boundary_source(m, s);
    case SourceKind::point: {
      if (s.points.empty()) throw UserError(Diagnostic::at(Severity::error, s.where, "source point needs a position"));
      SourceCut out;
      out.mesh = m;
      out.side.assign(static_cast<std::size_t>(m.vertices()), 1);
      int v = detail::nearest_vertex(m, vec(s.points[0]));
      require_near(m, s.points[0], v, s, "source point");
      out.source = {v};
      out.side[static_cast<std::size_t>(v)] = 0;
      return out;
    }
    case SourceKind::automatic: break;
  }
  WEAVE_ASSERT(s.kind != SourceKind::automatic, "source = auto is resolved before cut_source (choose_source)");
  WEAVE_ASSERT(false, "unknown source kind");
  return {};
}

}  // namespace weave::geom
