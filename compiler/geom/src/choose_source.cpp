// `source = auto`: candidates, the coarse screening and the score (no CGAL here).
#include "weave/geom/choose_source.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <memory>
#include <memory_resource>
#include <numbers>
#include <array>
#include <bit>
#include <cstdint>

#include <Eigen/Eigenvalues>

#include <fmt/core.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "topology.hpp"
#include "weave/geom/cut_source.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/interior_extrema.hpp"

namespace weave::geom {
namespace {

constexpr int coarse_target_faces = 2000;
/// The rough copy of the coarse mesh that screens every candidate first: it only picks the ones screened
/// again on the coarse mesh, and any target from 250 to 500 faces makes the same choices on the
/// benchmark's nine rows (bench/notes.md, stop 32, auto9); 350 also keeps their screening's best.
constexpr int rough_target_faces = 350;
constexpr int rough_from_faces = 1000;   ///< a coarse mesh of more faces gets a rough copy
constexpr int fine_stage1 = 8;           ///< of the first candidates, the best this many by the rough score are screened on the coarse mesh
constexpr int fine_stage2 = 6;           ///< of stage 2's refined planes, likewise
constexpr int hemisphere_normals = 48;
constexpr int offset_normals = 4;                                ///< stage 2 moves and turns the planes of this many best normals
constexpr double refine_angle = 5.0 * std::numbers::pi / 180;  ///< stage 2's turn of the best normals

Point3 pt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Area centroid and area-weighted covariance of the surface (per face: centroid, area).
struct Moments {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns: principal axes, largest spread first
  double area = 0;
};

Moments moments(const Mesh& m) {
  Moments out;
  std::vector<double> area(static_cast<std::size_t>(m.faces()));
  std::vector<Eigen::Vector3d> c(area.size());
  for (int f = 0; f < m.faces(); ++f) {
    const Eigen::Vector3d a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), d = m.vertex(m.F(f, 2));
    area[static_cast<std::size_t>(f)] = 0.5 * (b - a).cross(d - a).norm();
    c[static_cast<std::size_t>(f)] = (a + b + d) / 3.0;
    out.area += area[static_cast<std::size_t>(f)];
    out.centroid += area[static_cast<std::size_t>(f)] * c[static_cast<std::size_t>(f)];
  }
  if (out.area <= 0) return out;
  out.centroid /= out.area;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t f = 0; f < area.size(); ++f) {
    const Eigen::Vector3d d = c[f] - out.centroid;
    cov += area[f] * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / out.area);
  for (int i = 0; i < 3; ++i) out.axes.col(i) = eig.eigenvectors().col(2 - i);  // descending
  return out;
}

/// The sign convention of a plane normal: n and -n cut the same isocurves, so auto keeps the
/// one whose largest component is positive (the warps then run in the order of that axis).
Eigen::Vector3d canonical(Eigen::Vector3d n) {
  n.normalize();
  Eigen::Index i = 0;
  n.cwiseAbs().maxCoeff(&i);
  return n[i] < 0 ? Eigen::Vector3d(-n) : n;
}

/// Uniform grid over the vertices for nearest-vertex queries within a radius (fastest with cells
/// as large as the radius: the query then scans the 27 cells around the point; the answer does
/// not depend on the cell size). The cells are a dense array over the vertices' bounding box, each
/// cell's vertices side by side (counting sort); cells grow when the box would need more than
/// 8 cells a vertex; beside each cell's vertex ids, their positions (a query reads them in order).
class Grid {
 public:
  Grid(const Mesh& m, double cell) : cell_(cell) {
    const int nv = m.vertices();
    lo_ = nv ? Eigen::Vector3d(m.V.colwise().minCoeff().transpose()) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d hi = nv ? Eigen::Vector3d(m.V.colwise().maxCoeff().transpose()) : Eigen::Vector3d::Zero();
    const double limit = 8.0 * nv + 64;
    if (!(cell_ > 0)) cell_ = 1.0;  // a degenerate mesh (no edge length): any cell size gives the same answer
    for (int grow = 0; grow < 400; ++grow) {
      double cells = 1;
      for (int i = 0; i < 3; ++i) {
        n_[i] = static_cast<long long>(std::floor((hi[i] - lo_[i]) / cell_)) + 1;
        cells *= static_cast<double>(n_[i]);
      }
      if (cells <= limit) break;
      cell_ *= 1.26;  // about twice the volume a cell
    }
    // Far above the rounding of a cell's bounds and of `coords` (relative 1e-16 of the coordinates).
    slack_ = 1e-6 * cell_ + 1e-12 * (lo_.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff() + (hi - lo_).maxCoeff());
    start_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]) + 1, 0);
    std::vector<long long> at(static_cast<std::size_t>(nv));
    for (int v = 0; v < nv; ++v) {
      const auto c = coords(m.vertex(v));
      at[static_cast<std::size_t>(v)] = index(c[0], c[1], c[2]);
      ++start_[static_cast<std::size_t>(at[static_cast<std::size_t>(v)]) + 1];
    }
    for (std::size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
    items_.resize(static_cast<std::size_t>(nv));
    at_.resize(static_cast<std::size_t>(nv));
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int v = 0; v < nv; ++v) {
      const auto i = static_cast<std::size_t>(fill[static_cast<std::size_t>(at[static_cast<std::size_t>(v)])]++);
      items_[i] = v;
      at_[i] = m.vertex(v);
    }
  }
  /// Nearest vertex within `radius` of p, or -1 (of equally near ones the lowest index).
  int nearest(const Eigen::Vector3d& p, double radius) const {
    const long long r = static_cast<long long>(std::ceil(radius / cell_));
    const auto c = coords(p);
    long long from[3], to[3];
    for (int i = 0; i < 3; ++i) {
      from[i] = std::max<long long>(0, c[static_cast<std::size_t>(i)] - r);
      to[i] = std::min<long long>(n_[i] - 1, c[static_cast<std::size_t>(i)] + r);
      if (from[i] > to[i]) return -1;
    }
    // The answer is the least (distance, index) within the radius whatever the order the cells are
    // read in: p's own cell first, then only the cells that could hold a vertex as near as the best
    // so far (a lower bound from the cell's box, widened by `slack_` for the rounding of `coords`).
    int best = -1;
    double best_d = radius * radius;
    auto scan = [&](std::size_t k) {
      for (int i = start_[k]; i < start_[k + 1]; ++i) {
        const int v = items_[static_cast<std::size_t>(i)];
        const double d = (at_[static_cast<std::size_t>(i)] - p).squaredNorm();
        if (d < best_d || (d == best_d && v < best)) best_d = d, best = v;
      }
    };
    const bool inside = c[0] >= from[0] && c[0] <= to[0] && c[1] >= from[1] && c[1] <= to[1] && c[2] >= from[2] && c[2] <= to[2];
    if (inside) scan(static_cast<std::size_t>(index(c[0], c[1], c[2])));
    auto gap = [&](int i, long long x) {  // from p to the slab of cells x along axis i, never more than the truth
      const double a = lo_[i] + static_cast<double>(x) * cell_, b = a + cell_;
      const double g = x < c[static_cast<std::size_t>(i)] ? p[i] - b : x > c[static_cast<std::size_t>(i)] ? a - p[i] : 0.0;
      return std::max(0.0, g - slack_);
    };
    for (long long x = from[0]; x <= to[0]; ++x) {
      const double gx = gap(0, x), dx = gx * gx;
      if (dx > best_d) continue;
      for (long long y = from[1]; y <= to[1]; ++y) {
        const double gy = gap(1, y), dy = dx + gy * gy;
        if (dy > best_d) continue;
        for (long long z = from[2]; z <= to[2]; ++z) {
          if (inside && x == c[0] && y == c[1] && z == c[2]) continue;
          const double gz = gap(2, z);
          if (dy + gz * gz > best_d) continue;
          scan(static_cast<std::size_t>(index(x, y, z)));
        }
      }
    }
    return best;
  }

 private:
  std::array<long long, 3> coords(const Eigen::Vector3d& p) const {
    // Clamped far outside the box (a point off the surface): its cells are then out of range.
    auto axis = [&](int i) {
      const double t = std::floor((p[i] - lo_[i]) / cell_);
      return static_cast<long long>(std::clamp(t, -1e15, 1e15));
    };
    return {axis(0), axis(1), axis(2)};
  }
  long long index(long long x, long long y, long long z) const { return (x * n_[1] + y) * n_[2] + z; }
  double cell_, slack_ = 0;
  Eigen::Vector3d lo_;
  long long n_[3] = {1, 1, 1};
  std::vector<int> start_, items_;
  std::vector<Eigen::Vector3d> at_;  ///< the position of items_[i]
};

Eigen::Vector3d reflect(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& o) {
  return p - 2.0 * n.dot(p - o) * n;
}

/// For every vertex, the vertex nearest its mirror image (-1 when the image is off the surface).
std::vector<int> mirror_map(const Mesh& m, const MirrorPlane& mp) {
  const double edge = detail::mean_edge_length(m);
  Grid grid(m, 1.5 * edge);  // cells as large as the search radius: 27 cells a query instead of 125
  std::vector<int> out(static_cast<std::size_t>(m.vertices()));
  tbb::parallel_for(0, m.vertices(), [&](int v) {  // independent queries: on both cores
    out[static_cast<std::size_t>(v)] = grid.nearest(reflect(m.vertex(v), mp.normal, mp.point), 1.5 * edge);
  });
  return out;
}

double asymmetry(const Eigen::VectorXd& D, const std::vector<int>& partner) {
  double odd = 0;  // D(mirror(v)) = -D(v): the mirror swaps warp j and warp n + 1 - j
  int n = 0;
  for (std::size_t v = 0; v < partner.size(); ++v) {
    if (partner[v] < 0) continue;
    const double a = D[static_cast<Eigen::Index>(v)], b = D[partner[v]];
    odd += (a + b) * (a + b);
    ++n;
  }
  const double range = D.maxCoeff() - D.minCoeff();
  if (n == 0 || range <= 0) return 0;
  return std::min(1.0, std::sqrt(odd / n) / range);
}

/// The level sets D = k s_w on the coarse mesh: per level its length and the boundary crossings.
struct Levels {
  int first = 0;                  ///< k of levels[0]
  std::vector<double> length;     ///< mm
  std::vector<int> crossings;     ///< boundary edges the level crosses (2 per open piece)
};

Levels levels(const Mesh& m, const detail::Topology& t, const Eigen::VectorXd& D, double s_w) {
  Levels out;
  const double lo = D.minCoeff(), hi = D.maxCoeff();
  out.first = static_cast<int>(std::ceil(lo / s_w));
  const int last = static_cast<int>(std::floor(hi / s_w));
  const int n = std::max(0, last - out.first + 1);
  out.length.assign(static_cast<std::size_t>(n), 0.0);
  out.crossings.assign(static_cast<std::size_t>(n), 0);
  if (n == 0) return out;
  // Where the level crosses edge (a, b) of values da, db at positions pa, pb (false: it does not).
  auto crossing = [](double da, double db, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, double level,
                     Eigen::Vector3d& p) {
    if ((da - level) * (db - level) > 0 || da == db) return false;
    const double s = (level - da) / (db - da);
    if (s < 0 || s > 1) return false;
    p = (1 - s) * pa + s * pb;
    return true;
  };
  for (int f = 0; f < m.faces(); ++f) {
    const double d[3] = {D[m.F(f, 0)], D[m.F(f, 1)], D[m.F(f, 2)]};
    const double fl = std::min({d[0], d[1], d[2]}), fh = std::max({d[0], d[1], d[2]});
    int k = std::max(out.first, static_cast<int>(std::ceil(fl / s_w)));
    if (!(k * s_w <= fh && k <= last)) continue;  // no level crosses the face: its corners are not read
    const Eigen::Vector3d q[3] = {m.vertex(m.F(f, 0)), m.vertex(m.F(f, 1)), m.vertex(m.F(f, 2))};
    for (; k * s_w <= fh && k <= last; ++k) {
      const double level = k * s_w;
      Eigen::Vector3d p[3];
      int found = 0;
      for (int i = 0; i < 3; ++i) {  // the edges ab, bc, ca
        const int j = i == 2 ? 0 : i + 1;
        if (found < 2 && crossing(d[i], d[j], q[i], q[j], level, p[found])) ++found;
      }
      if (found == 2) out.length[static_cast<std::size_t>(k - out.first)] += (p[1] - p[0]).norm();
    }
  }
  for (std::size_t e = 0; e < t.edges.size(); ++e) {
    if (!t.is_boundary_edge(static_cast<int>(e))) continue;
    const double da = D[t.edges[e][0]], db = D[t.edges[e][1]];
    const double el = std::min(da, db), eh = std::max(da, db);
    for (int k = std::max(out.first, static_cast<int>(std::ceil(el / s_w))); k * s_w < eh && k <= last; ++k)
      if (k * s_w > el) ++out.crossings[static_cast<std::size_t>(k - out.first)];
  }
  return out;
}

/// A coarse copy of m with about `target` faces for screening: greedy shortest-edge collapses in
/// passes (each pass collapses an independent set of edges in order of length), each kept only
/// when it keeps the mesh a manifold disk (the link condition; an interior edge never joins two
/// boundary vertices) and turns no face by more than 60 degrees. Boundary vertices stay on the
/// boundary (an edge from the boundary collapses onto its boundary end). O(F) per pass.
/// `boundary`: m's boundary vertices (detail::boundary_vertices).
Mesh decimate(const Mesh& m, const std::vector<char>& boundary, int target) {
  std::vector<Eigen::Vector3d> V(static_cast<std::size_t>(m.vertices()));
  for (int v = 0; v < m.vertices(); ++v) V[static_cast<std::size_t>(v)] = m.vertex(v);
  std::vector<std::array<int, 3>> F(static_cast<std::size_t>(m.faces()));
  for (int f = 0; f < m.faces(); ++f) F[static_cast<std::size_t>(f)] = {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
  std::vector<char> alive(F.size(), 1);
  // Each vertex's faces in one arena (an allocation is a pointer bump, a free nothing: the lists were
  // about a tenth of the decimation's instructions in malloc and free), with room for twice its faces:
  // a collapse appends the other end's (a list that outgrows it moves within the arena).
  std::pmr::monotonic_buffer_resource arena(static_cast<std::size_t>(m.faces()) * 3 * 2 * sizeof(int) + 4096);
  std::pmr::vector<std::pmr::vector<int>> vf(V.size(), &arena);
  {
    std::vector<int> count(V.size(), 0);
    for (const auto& f : F)
      for (int v : f) ++count[static_cast<std::size_t>(v)];
    for (std::size_t v = 0; v < V.size(); ++v) vf[v].reserve(2 * static_cast<std::size_t>(count[v]));
  }
  for (std::size_t f = 0; f < F.size(); ++f)
    for (int v : F[f]) vf[static_cast<std::size_t>(v)].push_back(static_cast<int>(f));
  auto normal = [&](const std::array<int, 3>& f) {
    return (V[static_cast<std::size_t>(f[1])] - V[static_cast<std::size_t>(f[0])])
        .cross(V[static_cast<std::size_t>(f[2])] - V[static_cast<std::size_t>(f[0])]);
  };
  // Calls fn(w) once for each distinct neighbour w of v (the vertices of v's live faces): `seen`
  // stamps each with `mark`, a value no earlier call used (no list, no sort; only the set matters).
  auto each_neighbour = [&](int v, std::vector<int>& seen, int mark, auto&& fn) {
    for (int f : vf[static_cast<std::size_t>(v)])
      if (alive[static_cast<std::size_t>(f)])
        for (int w : F[static_cast<std::size_t>(f)])
          if (w != v && seen[static_cast<std::size_t>(w)] != mark) seen[static_cast<std::size_t>(w)] = mark, fn(w);
  };
  // A pass's candidates: every edge of the live faces once, in the order of (squared length, low end,
  // high end), an edge joining two boundary vertices from either side. `only` (when given) keeps the edges
  // with an end it marks.
  // An edge as two integers that order as (squared length, low end, high end) do: the bits of a
  // non-negative double order as the double, and (low << 32 | high) as the pair of ends.
  using Edge = std::pair<std::uint64_t, std::uint64_t>;
  const auto edge = [](double len, int a, int b) {
    return Edge{std::bit_cast<std::uint64_t>(len), static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint32_t>(b)};
  };
  // std::pair's own < goes through a three-way compare (C++20) that the sorts did not inline away.
  const auto edge_less = [](const Edge& x, const Edge& y) { return x.first != y.first ? x.first < y.first : x.second < y.second; };
  const auto low = [](const Edge& x) { return static_cast<int>(x.second >> 32); };
  const auto high = [](const Edge& x) { return static_cast<int>(x.second & 0xffffffffu); };
  auto emit = [&](std::size_t f, std::vector<Edge>& out, const std::vector<char>* only) {
    for (int i = 0; i < 3; ++i) {
      const int a = F[f][static_cast<std::size_t>(i)], b = F[f][static_cast<std::size_t>((i + 1) % 3)];
      if (only && !(*only)[static_cast<std::size_t>(a)] && !(*only)[static_cast<std::size_t>(b)]) continue;
      const double len = (V[static_cast<std::size_t>(a)] - V[static_cast<std::size_t>(b)]).squaredNorm();
      if (a < b) out.push_back(edge(len, a, b));
      else if (boundary[static_cast<std::size_t>(a)] && boundary[static_cast<std::size_t>(b)]) out.push_back(edge(len, b, a));
    }
  };
  std::vector<Edge> edges, fresh, next;
  for (std::size_t f = 0; f < F.size(); ++f) emit(f, edges, nullptr);
  std::sort(edges.begin(), edges.end(), edge_less);
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<int> shared, moved;
  std::vector<int> seen_a(V.size(), 0), seen_b(V.size(), 0);
  int mark = 0;
  std::vector<char> locked(V.size(), 0), touched(V.size(), 0);
  int faces = m.faces();
  for (int pass = 0; pass < 64 && faces > target; ++pass) {
    std::fill(locked.begin(), locked.end(), 0);
    moved.clear();
    int collapsed = 0;
    for (const Edge& e : edges) {
      if (faces <= target) break;
      int a = low(e), b = high(e);
      if (locked[static_cast<std::size_t>(a)] || locked[static_cast<std::size_t>(b)]) continue;
      shared.clear();
      for (int f : vf[static_cast<std::size_t>(a)]) {
        if (!alive[static_cast<std::size_t>(f)]) continue;
        const auto& t = F[static_cast<std::size_t>(f)];
        if (t[0] == b || t[1] == b || t[2] == b) shared.push_back(f);
      }
      const bool ba = boundary[static_cast<std::size_t>(a)], bb = boundary[static_cast<std::size_t>(b)];
      if (shared.empty() || shared.size() > 2) continue;
      if (shared.size() == 2 && ba && bb) continue;  // would pinch the disk
      if (shared.size() == 1 && !(ba && bb)) continue;
      // Link condition: a and b share exactly the opposite corners of their common faces.
      const int ma = ++mark, mb = ++mark;
      std::size_t degree_a = 0, degree_b = 0, common = 0;
      each_neighbour(a, seen_a, ma, [&](int) { ++degree_a; });
      each_neighbour(b, seen_b, mb, [&](int w) { ++degree_b, common += seen_a[static_cast<std::size_t>(w)] == ma; });
      if (common != shared.size()) continue;
      if (shared.size() == 1 && (degree_a <= 2 || degree_b <= 2)) continue;  // an ear: keep it
      if (bb && !ba) std::swap(a, b);  // keep the boundary end in place
      const Eigen::Vector3d p = (ba == bb) ? Eigen::Vector3d(0.5 * (V[static_cast<std::size_t>(a)] + V[static_cast<std::size_t>(b)]))
                                           : V[static_cast<std::size_t>(a)];
      bool ok = true;
      for (int v : {a, b})
        for (int f : vf[static_cast<std::size_t>(v)]) {
          if (!ok || !alive[static_cast<std::size_t>(f)] || std::find(shared.begin(), shared.end(), f) != shared.end()) continue;
          std::array<int, 3> t = F[static_cast<std::size_t>(f)];
          const Eigen::Vector3d before = normal(t);
          const Eigen::Vector3d keep_a = V[static_cast<std::size_t>(a)];
          V[static_cast<std::size_t>(a)] = p;
          for (int& w : t)
            if (w == b) w = a;
          const Eigen::Vector3d after = normal(t);
          V[static_cast<std::size_t>(a)] = keep_a;
          if (after.norm() < 1e-12 || before.dot(after) < 0.5 * before.norm() * after.norm()) ok = false;
        }
      if (!ok) continue;
      V[static_cast<std::size_t>(a)] = p;
      for (int f : shared) alive[static_cast<std::size_t>(f)] = 0;
      faces -= static_cast<int>(shared.size());
      // a's faces: its live ones, then b's (dropping the dead keeps the lists short; their order matters nowhere).
      auto& fa = vf[static_cast<std::size_t>(a)];
      fa.erase(std::remove_if(fa.begin(), fa.end(), [&](int f) { return !alive[static_cast<std::size_t>(f)]; }), fa.end());
      for (int f : vf[static_cast<std::size_t>(b)]) {
        if (!alive[static_cast<std::size_t>(f)]) continue;
        for (int& w : F[static_cast<std::size_t>(f)])
          if (w == b) w = a;
        fa.push_back(f);
      }
      vf[static_cast<std::size_t>(b)].clear();
      locked[static_cast<std::size_t>(a)] = locked[static_cast<std::size_t>(b)] = 1;
      each_neighbour(a, seen_a, ++mark, [&](int w) { locked[static_cast<std::size_t>(w)] = 1; });
      touched[static_cast<std::size_t>(a)] = touched[static_cast<std::size_t>(b)] = 1;
      moved.push_back(a);
      moved.push_back(b);
      ++collapsed;
    }
    if (collapsed == 0) break;
    // The next pass's edges, as sorting every live face's edges would give them: an edge with no end
    // a collapse moved keeps its faces and length, so the sorted list keeps it; the edges at the moved
    // ends (all on a's live faces: b has none left) are listed anew and merged in.
    fresh.clear();
    for (int v : moved)
      for (int f : vf[static_cast<std::size_t>(v)])
        if (alive[static_cast<std::size_t>(f)]) emit(static_cast<std::size_t>(f), fresh, &touched);
    std::sort(fresh.begin(), fresh.end(), edge_less);
    fresh.erase(std::unique(fresh.begin(), fresh.end()), fresh.end());
    // The kept edges (no touched end) and the fresh ones (a touched end: never equal to a kept one)
    // merged in one pass.
    next.clear();
    auto in = fresh.begin();
    for (const Edge& x : edges) {
      if (touched[static_cast<std::size_t>(low(x))] || touched[static_cast<std::size_t>(high(x))]) continue;
      while (in != fresh.end() && edge_less(*in, x)) next.push_back(*in++);
      next.push_back(x);
    }
    next.insert(next.end(), in, fresh.end());
    std::swap(edges, next);
    for (int v : moved) touched[static_cast<std::size_t>(v)] = 0;
  }
  std::vector<int> id(V.size(), -1);
  int n = 0;
  for (std::size_t f = 0; f < F.size(); ++f)
    if (alive[f])
      for (int v : F[f])
        if (id[static_cast<std::size_t>(v)] < 0) id[static_cast<std::size_t>(v)] = n++;
  Mesh out;
  out.V.resize(n, 3);
  for (std::size_t v = 0; v < V.size(); ++v)
    if (id[v] >= 0) out.V.row(id[v]) = V[v].transpose();
  out.F.resize(faces, 3);
  int k = 0;
  for (std::size_t f = 0; f < F.size(); ++f)
    if (alive[f]) {
      for (int i = 0; i < 3; ++i) out.F(k, i) = id[static_cast<std::size_t>(F[f][static_cast<std::size_t>(i)])];
      ++k;
    }
  return out;
}

/// Rounds a candidate to what its recipe text prints (normals to 1e-4, points to 0.01 mm), so that
/// pinning the printed text reproduces the choice exactly.
void pinnable(SourceSpec& s) {
  for (double& x : s.normal) x = std::round(x * 1e4) / 1e4;
  for (double& x : s.point) x = std::round(x * 100) / 100;
  for (auto& p : s.points)
    for (double& x : p) x = std::round(x * 100) / 100;
}

struct Coarse {
  Mesh mesh;
  std::vector<int> partner;  ///< mirror partner of each coarse vertex (empty: no mirror plane)
  double edge = 0;
  std::unique_ptr<detail::BaseFaceGeometry> geometry;  ///< the march's face geometry of `mesh`, for every candidate's cut
};

SourceScore screen_one(const Coarse& c, const SourceSpec& spec, const SurfaceJob& job) {
  SourceCut cut = detail::cut_source(c.mesh, spec, c.edge);
  const detail::Topology t(cut.mesh);  // its faces per vertex serve the march too
  Eigen::VectorXd D = c.geometry->fast_marching(cut.mesh, t.vertex_faces, cut.source);
  for (int v = 0; v < cut.mesh.vertices(); ++v) D[v] *= cut.side[static_cast<std::size_t>(v)] < 0 ? -1.0 : 1.0;
  const double s_w = job.stitch_width_mm, s_h = job.stitch_height_mm;
  const MachineBounds& bounds = job.source.bounds;
  SourceScore s;
  const Levels lv = levels(cut.mesh, t, D, s_w);
  s.warps = static_cast<int>(lv.length.size());
  double longest = 0, turns = 0, shear = 0;
  for (std::size_t k = 0; k < lv.length.size(); ++k) {
    longest = std::max(longest, lv.length[k]);
    s.splits += std::max(0, lv.crossings[k] / 2 - 1);
    if (k + 1 < lv.length.size()) {
      const double d = std::abs(lv.length[k + 1] - lv.length[k]);
      turns += d / s_h;
      const double sum = lv.length[k + 1] + lv.length[k];
      if (sum > 0) shear += (d / sum) * (d / sum);
    }
  }
  s.rows = static_cast<int>(std::ceil(longest / s_h));
  s.short_rows = turns;
  s.distortion = lv.length.size() > 1 ? std::sqrt(shear / static_cast<double>(lv.length.size() - 1)) : 0.0;
  s.darts = static_cast<int>(interior_extrema(cut.mesh, t, D, std::max(0.02 * s_w, 0.5 * c.edge)).size());
  if (!c.partner.empty()) s.asymmetry = asymmetry(D.head(c.mesh.vertices()), c.partner);
  // Hard constraints (the coarse field is a first-order overestimate: 3 % of slack on the warps).
  if (s.warps < 2) s.fits = false, s.why_not = fmt::format("{} warp", s.warps);
  else if (bounds.warps && s.warps > bounds.warps * 1.03) s.fits = false, s.why_not = fmt::format("{} warps > {}", s.warps, bounds.warps);
  else if (bounds.rows && s.rows > bounds.rows) s.fits = false, s.why_not = fmt::format("{} rows > {}", s.rows, bounds.rows);
  else if (s.darts > 0 && !job.auto_darts) s.fits = false, s.why_not = fmt::format("needs {} darts (darts = auto is off)", s.darts);
  total_score(s);
  return s;
}

std::vector<SourceCandidate> candidates(const Mesh& m, const Moments& mo, const std::optional<MirrorPlane>& mirror,
                                        unsigned families) {
  std::vector<SourceCandidate> out;
  if (families & family_planes) {
    std::vector<Eigen::Vector3d> normals;
    for (int i = 0; i < 3; ++i) normals.push_back(canonical(mo.axes.col(i)));
    if (mirror) normals.push_back(canonical(mirror->normal));
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < hemisphere_normals; ++i) {  // Fibonacci points on the upper hemisphere
      const double z = 1.0 - (i + 0.5) / hemisphere_normals;
      const double r = std::sqrt(std::max(0.0, 1 - z * z));
      normals.push_back(canonical(Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z)));
    }
    for (const auto& n : normals) {
      SourceCandidate c;
      c.family = "planes";
      c.spec.kind = SourceKind::plane;
      c.spec.normal = pt(n);
      c.spec.point = pt(mo.centroid);
      out.push_back(c);
    }
  }
  if (families & family_boundary) {
    detail::Topology t(m);
    auto loops = detail::boundary_loops(m, t);
    if (!loops.empty()) {
      const auto& loop = *std::max_element(loops.begin(), loops.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
      std::vector<double> arc{0};
      for (std::size_t i = 1; i <= loop.size(); ++i)
        arc.push_back(arc.back() + (m.vertex(loop[i % loop.size()]) - m.vertex(loop[i - 1])).norm());
      auto at = [&](double s) {
        auto it = std::lower_bound(arc.begin(), arc.end(), s);
        return loop[static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - arc.begin(), static_cast<std::ptrdiff_t>(loop.size()) - 1))];
      };
      constexpr int marks = 8;
      for (int i = 0; i < marks; ++i) {
        SourceCandidate c;
        c.family = "boundary";
        c.spec.kind = SourceKind::boundary;
        c.spec.points = {pt(m.vertex(at(arc.back() * i / marks))), pt(m.vertex(at(arc.back() * (i + 2) / marks)))};
        out.push_back(c);
      }
    }
  }
  if (families & family_points) {
    for (int i = 0; i < 3; ++i)
      for (double s : {1.0, -1.0}) {
        const Eigen::Vector3d a = s * mo.axes.col(i);
        int best = 0;
        for (int v = 1; v < m.vertices(); ++v)
          if (a.dot(m.vertex(v)) > a.dot(m.vertex(best))) best = v;
        SourceCandidate c;
        c.family = "points";
        c.spec.kind = SourceKind::point;
        c.spec.points = {pt(m.vertex(best))};
        out.push_back(c);
      }
  }
  return out;
}

Screening screen(const Mesh& m, const SurfaceJob& job, std::vector<SourceCandidate>* given, const Mesh* coarse);

}  // namespace

void total_score(SourceScore& s) {
  const double warps = std::max(1, s.warps);
  s.total = 4.0 * s.darts                       // a dart is a seam: worst after a hard failure
            + 10.0 * s.distortion               // 10 % RMS stitch distortion costs one point
            + 2.0 * s.splits / warps            // every warp split once: two points
            + 0.1 * s.short_rows / warps        // ten short-row turns per warp: one point
            + 0.2 * s.fidelity                  // a worst warp one stitch off: 0.2 points
            + 6.0 * s.asymmetry;                // a map with no mirror symmetry left: six points
}

bool better(const SourceScore& a, const SourceScore& b) {
  if (a.fits != b.fits) return a.fits;
  return a.total < b.total;
}

std::optional<MirrorPlane> find_mirror_plane(const Mesh& m) {
  if (m.vertices() < 4) return std::nullopt;
  const Moments mo = moments(m);
  const double edge = detail::mean_edge_length(m);
  Grid grid(m, 3 * edge);  // cells as large as the search radius
  std::optional<MirrorPlane> best;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d n = canonical(mo.axes.col(i));
    // Each vertex's distance on both cores, summed in vertex order (the same sum as one loop).
    std::vector<double> d(static_cast<std::size_t>(m.vertices()));
    std::vector<char> itself(d.size(), 0);
    tbb::parallel_for(0, m.vertices(), [&](int v) {
      const Eigen::Vector3d r = reflect(m.vertex(v), n, mo.centroid);
      const int q = grid.nearest(r, 3 * edge);
      d[static_cast<std::size_t>(v)] = q < 0 ? 3 * edge : (m.vertex(q) - r).norm();
      itself[static_cast<std::size_t>(v)] = q == v;
    });
    double sum = 0;
    for (const double x : d) sum += x * x;
    const double rms = std::sqrt(sum / m.vertices());
    // A plane that holds the surface (a flat plate's own plane, or a nearly flat one's) maps most
    // vertices onto themselves: no mirror, since its map is the identity and every field's D(v) + D(v)
    // would count as asymmetry. A true mirror plane maps onto themselves only the vertices near it.
    const auto fixed = std::count(itself.begin(), itself.end(), char{1});
    if (2 * fixed > m.vertices()) continue;
    if (rms < 0.75 * edge && (!best || rms < best->rms_mm)) best = MirrorPlane{n, mo.centroid, rms};
  }
  return best;
}

std::vector<int> mirror_partners(const Mesh& m, const MirrorPlane& mirror) { return mirror_map(m, mirror); }

double field_asymmetry(const Eigen::VectorXd& D, const std::vector<int>& partners) {
  return asymmetry(D.head(static_cast<Eigen::Index>(partners.size())), partners);
}

Screening screen_sources(const Mesh& m, const SurfaceJob& job) { return screen(m, job, nullptr, nullptr); }

Mesh screening_mesh(const Mesh& m) {
  if (m.faces() <= 2 * coarse_target_faces) return m;
  // The prepared mesh's topology is kept from its checks.
  return decimate(m, detail::boundary_vertices(m, *detail::shared_topology(m)), coarse_target_faces);
}

Screening screen_sources(const Mesh& m, const SurfaceJob& job, const Mesh& coarse) { return screen(m, job, nullptr, &coarse); }

Screening screen_candidates(const Mesh& m, const SurfaceJob& job, std::vector<SourceCandidate> list) {
  return screen(m, job, &list, nullptr);
}

namespace {

Screening screen(const Mesh& m, const SurfaceJob& job, std::vector<SourceCandidate>* given, const Mesh* coarse) {
  Screening out;
  const Moments mo = moments(m);
  Coarse c;
  c.mesh = coarse ? *coarse : screening_mesh(m);
  c.edge = detail::mean_edge_length(c.mesh);
  c.geometry = std::make_unique<detail::BaseFaceGeometry>(c.mesh);
  out.coarse_faces = c.mesh.faces();
  out.mirror = find_mirror_plane(c.mesh);
  if (out.mirror) c.partner = mirror_map(c.mesh, *out.mirror);
  auto list = given ? std::move(*given) : candidates(c.mesh, mo, out.mirror, job.source.families);
  for (auto& cand : list) pinnable(cand.spec);
  out.candidates = static_cast<int>(list.size());
  // Scores every candidate on `on` (independent: on both cores); false where one misses the surface
  // (a plane beside it).
  auto score_on = [&](std::vector<SourceCandidate>& cands, const Coarse& on) {
    std::vector<char> met(cands.size(), 0);
    tbb::parallel_for(std::size_t{0}, cands.size(), [&](std::size_t i) {
      SourceCandidate& cand = cands[i];
      cand.spec.where = job.source.where;
      try {
        cand.score = screen_one(on, cand.spec, job);
        met[i] = 1;
      } catch (const diag::UserError&) {
      }
    });
    return met;
  };
  const auto by_score = [](const SourceCandidate& a, const SourceCandidate& b) { return better(a.score, b.score); };
  // Stage 2: the best few plane normals of `ranked` again, with the plane moved +-1/4 of the extent,
  // and turned by 5 degrees four ways (a local refinement of the hemisphere's sampling).
  auto refine = [&](const std::vector<SourceCandidate>& ranked) {
    std::vector<SourceCandidate> moved;
    int planes = 0;
    for (const auto& r : ranked) {
      if (r.spec.kind != SourceKind::plane || !r.score.fits || planes >= offset_normals) continue;
      ++planes;
      const Eigen::Vector3d n(r.spec.normal[0], r.spec.normal[1], r.spec.normal[2]);
      double lo = 1e300, hi = -1e300;
      for (int v = 0; v < c.mesh.vertices(); ++v) {
        const double d = n.dot(c.mesh.vertex(v) - mo.centroid);
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
      for (double t : {-0.25, 0.25}) {
        SourceCandidate o = r;
        o.spec.point = pt(mo.centroid + (t * (hi - lo)) * n);
        pinnable(o.spec);
        moved.push_back(o);
      }
      const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
      for (const Eigen::Vector3d& d : {u, Eigen::Vector3d(-u), w, Eigen::Vector3d(-w)}) {
        SourceCandidate o = r;
        o.spec.normal = pt(canonical(std::cos(refine_angle) * n + std::sin(refine_angle) * d));
        pinnable(o.spec);
        moved.push_back(o);
      }
    }
    return moved;
  };
  if (given || c.mesh.faces() <= rough_from_faces) {
    // Every candidate on the coarse mesh (given lists, and surfaces too small for a rough copy).
    const auto met = score_on(list, c);
    for (std::size_t i = 0; i < list.size(); ++i)
      if (met[i]) out.ranked.push_back(std::move(list[i]));
    if (!given) {
      std::stable_sort(out.ranked.begin(), out.ranked.end(), by_score);
      std::vector<SourceCandidate> moved = refine(out.ranked);
      out.candidates += static_cast<int>(moved.size());
      const auto met2 = score_on(moved, c);
      for (std::size_t i = 0; i < moved.size(); ++i)
        if (met2[i]) out.ranked.push_back(std::move(moved[i]));
    }
    std::stable_sort(out.ranked.begin(), out.ranked.end(), by_score);
    out.fine = static_cast<int>(out.ranked.size());
    return out;
  }
  // Coarse to fine: every candidate but the priors is screened first on a rough copy of the coarse
  // mesh (about a sixth of its faces); the principal axes and the mirror normal (the priors, that finish
  // as the axis and mirror finalists) and the best `fine_stage1` others that fit by the rough score are
  // screened on the coarse mesh. Stage 2 refines the best coarse-screened normals,
  // screened rough, of which the best `fine_stage2` are screened again on the coarse mesh. `ranked`
  // holds the coarse-screened candidates, best first, then the rest with their rough scores
  // (SourceScore::rough), best first. The rough copy is made (a serial decimation of the coarse mesh)
  // while the priors, which go to the coarse mesh whatever a rough score would say, are screened there:
  // the same scores, on both cores.
  Coarse r;
  const std::size_t priors = std::min(list.size(), (job.source.families & family_planes) ? 3 + (out.mirror ? std::size_t{1} : 0) : 0);
  std::vector<SourceCandidate> prior_list(list.begin(), list.begin() + static_cast<std::ptrdiff_t>(priors));
  std::vector<char> prior_met;
  tbb::parallel_invoke([&] { prior_met = score_on(prior_list, c); },
                       [&] {
                         r.mesh = decimate(c.mesh, detail::boundary_vertices(c.mesh, detail::Topology(c.mesh)), rough_target_faces);
                         r.edge = detail::mean_edge_length(r.mesh);
                         r.geometry = std::make_unique<detail::BaseFaceGeometry>(r.mesh);
                         if (out.mirror) r.partner = mirror_map(r.mesh, *out.mirror);
                       });
  out.rough_faces = r.mesh.faces();
  std::vector<SourceCandidate> rough_only;
  // Screens `cands` after the first `screened` (screened on the coarse mesh already, `met` saying which
  // met it) rough, then the best `fine` of those that fit again on the coarse mesh; into out.ranked go
  // the first ones that met the coarse mesh, then those screened again, and the rest to rough_only.
  // Only the others are screened rough (their order by rough score is the same without the first
  // among them: a stable sort).
  auto coarse_to_fine = [&](std::vector<SourceCandidate> cands, std::vector<SourceCandidate> first, const std::vector<char>& met_first,
                            int fine) {
    std::vector<SourceCandidate> rough(cands.begin() + static_cast<std::ptrdiff_t>(first.size()), cands.end());
    const auto met = score_on(rough, r);
    std::vector<std::size_t> order;  // into `rough`
    for (std::size_t i = 0; i < rough.size(); ++i)
      if (met[i]) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return better(rough[a].score, rough[b].score); });
    std::vector<char> again(rough.size(), 0);
    int taken = 0;
    for (std::size_t i : order)
      if (taken < fine && rough[i].score.fits) again[i] = 1, ++taken;
    std::vector<SourceCandidate> fine_list;
    for (std::size_t i = 0; i < rough.size(); ++i)
      if (again[i]) fine_list.push_back(cands[first.size() + i]);
    const auto fine_met = score_on(fine_list, c);
    for (std::size_t i = 0; i < first.size(); ++i)
      if (met_first[i]) out.ranked.push_back(std::move(first[i]));
    for (std::size_t i = 0; i < fine_list.size(); ++i)
      if (fine_met[i]) out.ranked.push_back(std::move(fine_list[i]));
    for (std::size_t i : order)
      if (!again[i]) {
        rough[i].score.rough = true;
        rough_only.push_back(std::move(rough[i]));
      }
  };
  coarse_to_fine(std::move(list), std::move(prior_list), prior_met, fine_stage1);
  std::stable_sort(out.ranked.begin(), out.ranked.end(), by_score);
  std::vector<SourceCandidate> moved = refine(out.ranked);
  out.candidates += static_cast<int>(moved.size());
  coarse_to_fine(std::move(moved), {}, {}, fine_stage2);
  std::stable_sort(out.ranked.begin(), out.ranked.end(), by_score);
  std::stable_sort(rough_only.begin(), rough_only.end(), by_score);
  out.fine = static_cast<int>(out.ranked.size());
  for (auto& x : rough_only) out.ranked.push_back(std::move(x));
  return out;
}

}  // namespace

std::string recipe_text(const SourceSpec& s) {
  auto p3 = [](const Point3& p, const char* unit) {
    return fmt::format("[{:.8g}, {:.8g}, {:.8g}]{}", p[0] == 0 ? 0.0 : p[0], p[1] == 0 ? 0.0 : p[1], p[2] == 0 ? 0.0 : p[2], unit);
  };
  switch (s.kind) {
    case SourceKind::plane: return fmt::format("plane(normal = {}, point = {})", p3(s.normal, ""), p3(s.point, " mm"));
    case SourceKind::boundary: return fmt::format("boundary(from = {}, to = {})", p3(s.points.at(0), " mm"), p3(s.points.at(1), " mm"));
    case SourceKind::point: return fmt::format("point(at = {})", p3(s.points.at(0), " mm"));
    case SourceKind::polyline: {
      std::string list;
      for (const auto& p : s.points) list += (list.empty() ? "" : ", ") + p3(p, "");
      return fmt::format("polyline(points = [{}])", list);
    }
    case SourceKind::automatic: break;
  }
  return "auto";
}

}  // namespace weave::geom
