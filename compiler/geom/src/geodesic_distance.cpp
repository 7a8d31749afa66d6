// Fast marching geodesic distance with obtuse-corner unfolding.
#include "weave/geom/geodesic_distance.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_group.h>

#include "topology.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::geom {
namespace {

using Eigen::Vector2d;
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr long richardson_face_limit = 2'400'000;  // subdivided faces: beyond, the mesh is fine enough as is
constexpr double refine_above = 1e-3;              // mean relative Richardson correction that asks for h/4

double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Distance at the origin C given settled values dA, dB at A = a, B = b (vectors from C, in the
// face plane): the planar front through both, when it arrives from inside the angle ACB.
double planar_update(const Vector2d& a, const Vector2d& b, double dA, double dB) {
  const double aa = a.dot(a), ab = a.dot(b), bb = b.dot(b);
  const double det = aa * bb - ab * ab;
  if (det <= 1e-14 * aa * bb) return inf;
  // G^-1 = [bb -ab; -ab aa] / det
  auto ginv = [&](double x, double y) { return Vector2d((bb * x - ab * y) / det, (-ab * x + aa * y) / det); };
  const Vector2d g1 = ginv(1, 1), gd = ginv(dA, dB);
  const double qa = g1.x() + g1.y();
  const double qb = gd.x() + gd.y();  // 1' G^-1 d
  const double qc = dA * gd.x() + dB * gd.y() - 1.0;
  const double disc = qb * qb - qa * qc;
  if (disc < 0 || qa <= 0) return inf;
  const double p = (qb + std::sqrt(disc)) / qa;
  const Vector2d alpha = ginv(dA - p, dB - p);
  if (alpha.x() > 0 || alpha.y() > 0 || p < std::max(dA, dB)) return inf;
  return p;
}

struct Corner {
  Vector2d a = Vector2d::Zero(), b = Vector2d::Zero();  // the other two corners, C at the origin
  int va, vb;         // their vertex ids
  int virt = -1;      // obtuse corner: the unfolded vertex inside the cone, or -1
  Vector2d d = Vector2d::Zero();  // its unfolded position
};

// For an obtuse corner (C; A, B) of face f: unfold faces across AB, then across the edge the cone
// still crosses, until a vertex falls inside the cone. Returns the vertex and its position.
// With `label` (a signed field marched one side at a time), a vertex on the other side of the
// source is never taken: a geodesic does not cross its source, and each side's march then reads
// only its own side's distances.
std::pair<int, Vector2d> unfold(const Mesh& m, const detail::Topology& t, int f, const Corner& c,
                                const std::vector<signed char>* label, int side_c) {
  Vector2d A = c.a, B = c.b;
  int ia = c.va, ib = c.vb, face = f;
  for (int depth = 0; depth < 16; ++depth) {
    int e = t.find_edge(std::min(ia, ib), std::max(ia, ib));
    int g = t.opposite_face(e, face);
    if (g < 0) return {-1, Vector2d::Zero()};
    int vd = -1;
    for (int i = 0; i < 3; ++i)
      if (m.F(g, i) != ia && m.F(g, i) != ib) vd = m.F(g, i);
    // D at distances |DA|, |DB| from A and B, on the side of AB away from `from`.
    const double la = (m.vertex(vd) - m.vertex(ia)).norm(), lb = (m.vertex(vd) - m.vertex(ib)).norm();
    const Vector2d ab = B - A;
    const double L = ab.norm();
    const double x = (la * la - lb * lb + L * L) / (2 * L);
    const double y = std::sqrt(std::max(0.0, la * la - x * x));
    const Vector2d u = ab / L, nrm(-u.y(), u.x());
    // C (origin) must be on the negative side of nrm: flip if needed.
    const double side = nrm.dot(-A) < 0 ? 1.0 : -1.0;
    const Vector2d D = A + x * u + side * y * nrm;
    const double ca = cross2(c.a, D), cb = cross2(D, c.b);
    if (ca > 0 && cb > 0) {
      if (label && side_c != 0 && (*label)[static_cast<std::size_t>(vd)] == -side_c) return {-1, Vector2d::Zero()};
      return {vd, D};
    }
    if (ca <= 0) {  // D beyond ray CA: the cone crosses edge D-B
      A = D, ia = vd;
    } else {  // beyond ray CB: the cone crosses A-D
      B = D, ib = vd;
    }
    face = g;
  }
  return {-1, Vector2d::Zero()};
}

// One Richardson level: a mesh, its sources and, for a signed field, each vertex's side (+1, -1,
// 0 on the source); `label` is empty for an unsigned field.
struct Level {
  std::unique_ptr<const Mesh> own;  // a subdivided level's mesh; the coarse one is the caller's
  const Mesh* mesh = nullptr;
  std::vector<int> sources;
  std::vector<signed char> label;
};

// 1-to-4 midpoint subdivision: the same polyhedral surface with edges half as long. Coarse
// vertices keep their ids; the midpoint of edge e is vertex nv + e. Sources grow by the
// midpoints of edges joining two sources; a midpoint takes the side of its edge's ends.
Level subdivide(const Level& in, const detail::Topology& t) {
  const Mesh& m = *in.mesh;
  const int nv = m.vertices(), ne = static_cast<int>(t.edges.size());
  Level out;
  auto made = std::make_unique<Mesh>();
  Mesh& s = *made;
  s.V.resize(nv + ne, 3);
  s.V.topRows(nv) = m.V;
  for (int e = 0; e < ne; ++e)
    s.V.row(nv + e) = 0.5 * (m.V.row(t.edges[static_cast<std::size_t>(e)][0]) + m.V.row(t.edges[static_cast<std::size_t>(e)][1]));
  s.F.resize(4 * m.faces(), 3);
  for (int f = 0; f < m.faces(); ++f) {
    // face_edges(f, i) is opposite corner i.
    int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    int ea = nv + t.face_edges(f, 0), eb = nv + t.face_edges(f, 1), ec = nv + t.face_edges(f, 2);
    s.F.row(4 * f + 0) << a, ec, eb;
    s.F.row(4 * f + 1) << ec, b, ea;
    s.F.row(4 * f + 2) << eb, ea, c;
    s.F.row(4 * f + 3) << ea, eb, ec;
  }
  out.mesh = made.get();
  out.own = std::move(made);
  std::vector<char> is_src(static_cast<std::size_t>(nv), 0);
  for (int v : in.sources) is_src[static_cast<std::size_t>(v)] = 1;
  out.sources = in.sources;
  for (int e = 0; e < ne; ++e)
    if (is_src[static_cast<std::size_t>(t.edges[static_cast<std::size_t>(e)][0])] && is_src[static_cast<std::size_t>(t.edges[static_cast<std::size_t>(e)][1])])
      out.sources.push_back(nv + e);
  if (!in.label.empty()) {
    out.label.resize(static_cast<std::size_t>(nv + ne));
    std::copy(in.label.begin(), in.label.end(), out.label.begin());
    for (int e = 0; e < ne; ++e) {
      const auto& ed = t.edges[static_cast<std::size_t>(e)];
      const signed char a = in.label[static_cast<std::size_t>(ed[0])];
      out.label[static_cast<std::size_t>(nv + e)] = a != 0 ? a : in.label[static_cast<std::size_t>(ed[1])];
    }
  }
  return out;
}

// A point source: the vertices within `rings` edge rings get their straight-line distance
// (exact to O(d^3 K) on a smooth surface), so that the front starts as a circle instead of
// fast marching's poor first rings around a point.
std::vector<std::pair<int, double>> point_seeds(const Mesh& m, const detail::Topology& t, int source, int rings) {
  std::vector<std::pair<int, double>> seeds{{source, 0.0}};
  std::vector<char> seen(static_cast<std::size_t>(m.vertices()), 0);
  seen[static_cast<std::size_t>(source)] = 1;
  std::vector<int> front{source};
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int v : front)
      for (int f : t.vertex_faces[static_cast<std::size_t>(v)])
        for (int i = 0; i < 3; ++i) {
          int u = m.F(f, i);
          if (seen[static_cast<std::size_t>(u)]) continue;
          seen[static_cast<std::size_t>(u)] = 1;
          next.push_back(u);
          seeds.emplace_back(u, (m.vertex(u) - m.vertex(source)).norm());
        }
    front = std::move(next);
  }
  return seeds;
}

// The side labels of a signed field when its two sides can be marched apart: both sides present,
// the zero-side vertices exactly the sources, and no face with vertices on both sides (the
// source cut is made of mesh edges). Otherwise empty: one march over the whole mesh.
std::vector<signed char> split_labels(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side) {
  const auto nv = static_cast<std::size_t>(m.vertices());
  if (side.size() != nv) return {};
  std::vector<signed char> label(nv);
  bool pos = false, neg = false;
  for (std::size_t v = 0; v < nv; ++v) {
    label[v] = static_cast<signed char>(side[v] > 0 ? 1 : side[v] < 0 ? -1 : 0);
    pos |= label[v] > 0, neg |= label[v] < 0;
  }
  if (!pos || !neg) return {};
  std::size_t zeros = 0;
  for (signed char l : label) zeros += l == 0;
  std::vector<char> is_src(nv, 0);
  for (int s : sources) {
    if (label[static_cast<std::size_t>(s)] != 0 || is_src[static_cast<std::size_t>(s)]) return {};
    is_src[static_cast<std::size_t>(s)] = 1;
  }
  if (zeros != sources.size()) return {};
  for (int f = 0; f < m.faces(); ++f) {
    int p = 0, n = 0;
    for (int i = 0; i < 3; ++i) p |= label[static_cast<std::size_t>(m.F(f, i))] > 0, n |= label[static_cast<std::size_t>(m.F(f, i))] < 0;
    if (p && n) return {};
  }
  return label;
}

// One fast-marching solve from (vertex, initial distance) seeds, on m with its topology t. With
// `label` (split_labels; every seed at distance 0) the two sides are marched apart, one core each.
// When `cancel` becomes true the solve stops early and returns an empty vector.
Eigen::VectorXd march(const Mesh& m, const detail::Topology& t, const std::vector<std::pair<int, double>>& seeds,
                      const std::vector<signed char>* label, const std::atomic<bool>* cancel = nullptr);

Eigen::VectorXd solve(const Level& level, const detail::Topology& t, bool point, int rings,
                      const std::atomic<bool>* cancel = nullptr) {
  std::vector<std::pair<int, double>> seeds;
  if (point) seeds = point_seeds(*level.mesh, t, level.sources[0], rings);
  else for (int v : level.sources) seeds.emplace_back(v, 0.0);
  return march(*level.mesh, t, seeds, level.label.empty() ? nullptr : &level.label, cancel);
}

}  // namespace

struct GeodesicField::State {
  int nv = 0;
  bool point = false;
  std::vector<int> sources, side;
  bool complete = false, refine = false;
  Eigen::VectorXd coarse, half, quarter, values;
  Level fine;
  std::optional<detail::Topology> tf;

  // The field from unsigned level solves: 0 on the sources, >= 0, negated on side < 0.
  void set_values(Eigen::VectorXd D) {
    for (int v : sources) D[v] = 0;
    D = D.cwiseMax(0.0);
    if (!side.empty())
      for (int v = 0; v < nv; ++v) D[v] *= side[static_cast<std::size_t>(v)] < 0 ? -1.0 : 1.0;
    values = std::move(D);
  }
};

GeodesicField::GeodesicField(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side, bool expect_refine)
    : s_(std::make_unique<State>()) {
  WEAVE_ASSERT(!sources.empty(), "the field needs a source");
  WEAVE_ASSERT(side.empty() || side.size() == static_cast<std::size_t>(m.vertices()), "one side per vertex");
  State& st = *s_;
  st.nv = m.vertices();
  st.point = sources.size() == 1;
  st.sources = sources;
  st.side = side;
  Level base;
  base.mesh = &m;
  base.sources = sources;
  if (!st.point && !side.empty()) base.label = split_labels(m, sources, side);
  const auto shared = detail::shared_topology(m);
  const detail::Topology& tm = *shared;
  if (4L * m.faces() > richardson_face_limit) {
    st.set_values(solve(base, tm, st.point, 2));
    st.complete = true;
    return;
  }
  const bool may_refine = 16L * m.faces() <= richardson_face_limit;
  // The h solve and the subdivision (mesh and adjacency, as costly as a solve) are independent:
  // one core each. h/2 then needs both. When h/4 is expected (a dart round re-solving a surface
  // that needed it), its subdivision and solve start as soon as h/2's mesh exists and are
  // cancelled if the correction does not ask for them. The result is the same either way.
  std::atomic<bool> not_needed{false};
  tbb::task_group coarse_group, quarter_group;
  coarse_group.run([&] { st.coarse = solve(base, tm, st.point, 2); });
  st.fine = subdivide(base, tm);
  st.tf.emplace(detail::Topology::of_subdivision(m, tm, *st.fine.mesh));
  if (expect_refine && may_refine)
    quarter_group.run([&] {
      Level finer = subdivide(st.fine, *st.tf);
      if (not_needed) return;
      const auto tq = detail::Topology::of_subdivision(*st.fine.mesh, *st.tf, *finer.mesh);
      if (not_needed) return;
      st.quarter = solve(finer, tq, st.point, 8, &not_needed);
    });
  st.half = solve(st.fine, *st.tf, st.point, 4);
  coarse_group.wait();
  // The Richardson correction |D_{h/2} - D_h| estimates fast marching's own error. Where it is
  // large (steep, strongly curved surfaces such as the triple peak), go one level finer.
  const double skip = 2 * detail::mean_edge_length(m);
  double corr = 0;
  int n = 0;
  for (int v = 0; v < st.nv; ++v)
    if (st.half[v] > skip) corr += std::abs(st.half[v] - st.coarse[v]) / st.half[v], ++n;
  corr = n ? corr / n : 0;
  st.refine = corr > refine_above && may_refine;
  if (!st.refine) not_needed = true;
  quarter_group.wait();
  // First-order error: D_h = D + c h + O(h^2), so 2 D_{h/2} - D_h cancels the c h term. While
  // h/4 is pending this is the estimate that finds the interior extrema.
  st.set_values(2.0 * st.half.head(st.nv) - st.coarse);
  if (!st.refine) {
    st.complete = true;
    st.fine = {};
    st.tf.reset();
  } else if (st.quarter.size() > st.nv) {
    finish();
  }
}

GeodesicField::~GeodesicField() = default;
GeodesicField::GeodesicField(GeodesicField&&) noexcept = default;
GeodesicField& GeodesicField::operator=(GeodesicField&&) noexcept = default;

bool GeodesicField::complete() const { return s_->complete; }
bool GeodesicField::refined() const { return s_->refine; }
const Eigen::VectorXd& GeodesicField::values() const { return s_->values; }

void GeodesicField::finish() {
  State& st = *s_;
  if (st.complete) return;
  if (st.quarter.size() <= st.nv) {
    const Level finer = subdivide(st.fine, *st.tf);
    const auto tq = detail::Topology::of_subdivision(*st.fine.mesh, *st.tf, *finer.mesh);
    st.quarter = solve(finer, tq, st.point, 8);
  }
  st.set_values(2.0 * st.quarter.head(st.nv) - st.half.head(st.nv));
  st.complete = true;
  st.fine = {};
  st.tf.reset();
  st.quarter.resize(0);
}

Eigen::VectorXd geodesic_distance(const Mesh& m, const std::vector<int>& sources) {
  GeodesicField field(m, sources, {});
  field.finish();
  return field.values();
}

Eigen::VectorXd fast_marching(const Mesh& m, const std::vector<int>& sources) {
  std::vector<std::pair<int, double>> seeds;
  for (int s : sources) seeds.emplace_back(s, 0.0);
  return march(m, detail::Topology(m), seeds, nullptr);
}

namespace {

Eigen::VectorXd march(const Mesh& m, const detail::Topology& t, const std::vector<std::pair<int, double>>& seeds,
                      const std::vector<signed char>* label, const std::atomic<bool>* cancel) {
  WEAVE_ASSERT(!seeds.empty(), "the field needs a source");
  const int nv = m.vertices(), nf = m.faces();
  auto side_of = [&](int v) { return label ? static_cast<int>((*label)[static_cast<std::size_t>(v)]) : 1; };

  // Corner geometry is recomputed on the fly (cheaper than storing it for 3 F corners); only
  // the obtuse corners' unfolded vertices are stored, with the reverse links that make an
  // unfolded vertex update the corner when it settles. Positions and faces are read from
  // row-major copies: a corner then touches one cache line per vertex instead of three (the
  // arithmetic, and so the field, is unchanged).
  std::vector<Eigen::Vector3d> P(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) P[static_cast<std::size_t>(v)] = m.vertex(v);
  std::vector<std::array<int, 3>> T(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) T[static_cast<std::size_t>(f)] = {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
  auto tri = [&](int f, int i) { return T[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)]; };
  auto pos3 = [&](int v) -> const Eigen::Vector3d& { return P[static_cast<std::size_t>(v)]; };
  auto corner_at = [&](int f, int i) {
    Corner c;
    const int vc = tri(f, i);
    c.va = tri(f, (i + 1) % 3), c.vb = tri(f, (i + 2) % 3);
    Eigen::Vector3d a = pos3(c.va) - pos3(vc), b = pos3(c.vb) - pos3(vc);
    const double la = a.norm(), bx = a.dot(b) / la;
    c.a = Vector2d(la, 0);
    c.b = Vector2d(bx, std::sqrt(std::max(0.0, b.squaredNorm() - bx * bx)));
    return c;
  };
  // A vertex seeded at distance 0 is never updated: its corners need no unfolding.
  std::vector<char> zero_seed(static_cast<std::size_t>(nv), 0);
  for (auto [s, d0] : seeds) {
    WEAVE_ASSERT(s >= 0 && s < nv, "source vertex out of range");
    if (d0 == 0) zero_seed[static_cast<std::size_t>(s)] = 1;
  }
  std::vector<int> obtuse(static_cast<std::size_t>(nf) * 3, -1);  // corner id -> index in virts
  std::vector<std::pair<int, Vector2d>> virts;
  std::vector<std::pair<int, int>> dep_pairs;  // (unfolded vertex, corner id)
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i) {
      const int vc = tri(f, i);
      if (zero_seed[static_cast<std::size_t>(vc)]) continue;
      Eigen::Vector3d a = pos3(tri(f, (i + 1) % 3)) - pos3(vc), b = pos3(tri(f, (i + 2) % 3)) - pos3(vc);
      if (a.dot(b) >= 0) continue;  // not obtuse
      auto [vd, pos] = unfold(m, t, f, corner_at(f, i), label, side_of(vc));
      if (vd < 0) continue;
      obtuse[static_cast<std::size_t>(3 * f + i)] = static_cast<int>(virts.size());
      virts.emplace_back(vd, pos);
      dep_pairs.emplace_back(vd, 3 * f + i);
    }
  const detail::Csr dependents = detail::Csr::from_pairs(static_cast<std::size_t>(nv), dep_pairs);

  Eigen::VectorXd D = Eigen::VectorXd::Constant(nv, inf);
  std::vector<char> alive(static_cast<std::size_t>(nv), 0);
  auto corner_update = [&](int cid) {
    Corner c = corner_at(cid / 3, cid % 3);
    if (int o = obtuse[static_cast<std::size_t>(cid)]; o >= 0) c.virt = virts[static_cast<std::size_t>(o)].first, c.d = virts[static_cast<std::size_t>(o)].second;
    const bool ka = alive[static_cast<std::size_t>(c.va)], kb = alive[static_cast<std::size_t>(c.vb)];
    const double da = D[c.va], db = D[c.vb];
    double best = inf;
    if (ka) best = std::min(best, da + c.a.norm());
    if (kb) best = std::min(best, db + c.b.norm());
    if (c.virt < 0) {
      if (ka && kb) best = std::min(best, planar_update(c.a, c.b, da, db));
    } else if (alive[static_cast<std::size_t>(c.virt)]) {
      const double dd = D[c.virt];
      best = std::min(best, dd + c.d.norm());
      if (ka) best = std::min(best, planar_update(c.a, c.d, da, dd));
      if (kb) best = std::min(best, planar_update(c.d, c.b, dd, db));
    } else if (ka && kb) {
      best = std::min(best, planar_update(c.a, c.b, da, db));
    }
    return best;
  };

  // The march of one side (part = +1 or -1, its zero seeds settled beforehand) or of the whole
  // mesh (part = 0). Each side writes only its own vertices' D, alive and pos, and reads only its
  // own and the seeds' (split_labels, unfold): the two sides run at once without sharing a write.
  std::vector<int> pos(static_cast<std::size_t>(nv), -1);
  auto run = [&](int part) {
    // Indexed binary min-heap on (D[v], v) with decrease-key: each vertex is in it at most once
    // (no stale entries), and the settle order is the same as a heap of (distance, vertex) pairs.
    std::vector<int> heap;
    heap.reserve(1024);
    auto less = [&](int a, int b) { return D[a] < D[b] || (D[a] == D[b] && a < b); };
    auto place = [&](std::size_t i, int v) { heap[i] = v, pos[static_cast<std::size_t>(v)] = static_cast<int>(i); };
    auto sift_up = [&](std::size_t i) {
      const int v = heap[i];
      while (i > 0) {
        const std::size_t p = (i - 1) / 2;
        if (!less(v, heap[p])) break;
        place(i, heap[p]);
        i = p;
      }
      place(i, v);
    };
    auto sift_down = [&](std::size_t i) {
      const int v = heap[i];
      const std::size_t n = heap.size();
      for (;;) {
        std::size_t c = 2 * i + 1;
        if (c >= n) break;
        if (c + 1 < n && less(heap[c + 1], heap[c])) ++c;
        if (!less(heap[c], v)) break;
        place(i, heap[c]);
        i = c;
      }
      place(i, v);
    };
    auto push_or_decrease = [&](int v) {
      if (pos[static_cast<std::size_t>(v)] < 0) {
        heap.push_back(v);
        sift_up(heap.size() - 1);
      } else {
        sift_up(static_cast<std::size_t>(pos[static_cast<std::size_t>(v)]));
      }
    };
    auto relax = [&](int vc, int cid) {
      if (alive[static_cast<std::size_t>(vc)]) return;
      double d = corner_update(cid);
      if (d < D[vc]) {
        D[vc] = d;
        push_or_decrease(vc);
      }
    };
    auto relax_around = [&](int v) {
      for (int f : t.vertex_faces[static_cast<std::size_t>(v)])
        for (int i = 0; i < 3; ++i)
          if (tri(f, i) != v && (part == 0 || side_of(tri(f, i)) == part)) relax(tri(f, i), f * 3 + i);
      for (int cid : dependents[static_cast<std::size_t>(v)])
        if (part == 0 || side_of(tri(cid / 3, cid % 3)) == part) relax(tri(cid / 3, cid % 3), cid);
    };
    if (part == 0) {
      for (auto [s, d0] : seeds)
        if (d0 < D[s]) {
          D[s] = d0;
          push_or_decrease(s);
        }
    } else {
      // The seeds, all at distance 0, settle before any other vertex; settling them all at once
      // gives the same values as one by one (every later corner update sees all of them).
      for (auto [s, d0] : seeds) relax_around(s);
    }
    for (std::size_t settled = 0; !heap.empty(); ++settled) {
      if (cancel && (settled & 4095) == 0 && cancel->load(std::memory_order_relaxed)) return false;
      const int v = heap.front();
      pos[static_cast<std::size_t>(v)] = -1;
      const int last = heap.back();
      heap.pop_back();
      if (!heap.empty()) {
        heap.front() = last;
        sift_down(0);
      }
      alive[static_cast<std::size_t>(v)] = 1;
      relax_around(v);
    }
    return true;
  };
  bool done = true;
  if (label) {
    for (auto [s, d0] : seeds) {
      WEAVE_ASSERT(d0 == 0 && (*label)[static_cast<std::size_t>(s)] == 0, "a split march starts from its zero seeds");
      D[s] = 0;
      alive[static_cast<std::size_t>(s)] = 1;
    }
    bool pos_done = true, neg_done = true;
    tbb::parallel_invoke([&] { pos_done = run(1); }, [&] { neg_done = run(-1); });
    done = pos_done && neg_done;
  } else {
    done = run(0);
  }
  if (!done) return {};
  for (int v = 0; v < nv; ++v)
    if (!std::isfinite(D[v]) || D[v] < 0)
      diag::internal_error(__FILE__, __LINE__, fmt::format("geodesic distance not finite at vertex {} of {}", v, nv));
  return D;
}

}  // namespace

Eigen::VectorXd signed_geodesic_distance(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side) {
  GeodesicField field(m, sources, side);
  field.finish();
  return field.values();
}

}  // namespace weave::geom
