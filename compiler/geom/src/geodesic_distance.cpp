// Fast marching geodesic distance with obtuse-corner unfolding.
#include "weave/geom/geodesic_distance.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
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

// A face's corners after corner i, (i + 1) % 3 and (i + 2) % 3, read from a table in the march's
// inner loop (a load instead of a multiply, shift and subtract each).
constexpr std::array<int, 3> next_corner{1, 2, 0}, prev_corner{2, 0, 1};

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
  int va = -1, vb = -1;                                 // their vertex ids
};

// The geometry of every face of a base mesh that the march needs, computed once and shared by
// its Richardson levels: the squared and plain lengths of the edge opposite each corner, the
// inverse squared doubled area 1 / det of the Gram matrix of two edges at a corner (the same at
// all three), and per corner det / |AB|^2 (the inverse of qa = 1' G^-1 1 of planar_update), 0 when
// the corner has no planar update (a degenerate face). The 1-to-4 subdivision makes every child
// face similar to its parent with corner i mapped to corner i at half the size (the corner
// children by a homothety, the centre child by a point reflection), so face f of the level
// subdivided `shift` times is base face f >> 2 shift scaled by s = 2^-shift, and its updates are
// the base face's on distances divided by s, times s (exact: powers of two). The march then reads
// no vertex position and takes one square root (the planar front's) and no division per corner;
// the values differ from geometry recomputed from the rounded midpoint coordinates only in
// rounding.
// An allocator that default-initializes what a vector value-initializes: a table of plain records
// sized once and then filled in full (the face frames, the march's face records) is not zeroed first.
template <typename T>
struct FilledLater : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = FilledLater<U>;
  };
  FilledLater() = default;
  template <typename U>
  FilledLater(const FilledLater<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

struct FaceFrame {  // plain: frame_of() value-initialises it, then sets what it needs
  std::array<double, 3> e2, e, icq;
  double idet;
};
using FaceFrames = std::vector<FaceFrame, FilledLater<FaceFrame>>;

// The squared lengths of the edges opposite the corners of face f.
using EdgeSquares = std::array<double, 3>;
EdgeSquares edge_squares(const Mesh& m, int f) {
  EdgeSquares e2;
  for (int i = 0; i < 3; ++i)
    e2[static_cast<std::size_t>(i)] = (m.vertex(m.F(f, (i + 1) % 3)) - m.vertex(m.F(f, (i + 2) % 3))).squaredNorm();
  return e2;
}

// The frame of a face from its squared edge lengths (all it depends on).
FaceFrame frame_of(const EdgeSquares& e2) {
  FaceFrame fr{};
  fr.e2 = e2;
  for (int i = 0; i < 3; ++i) fr.e[static_cast<std::size_t>(i)] = std::sqrt(fr.e2[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i) {
    const double aa = fr.e2[static_cast<std::size_t>((i + 2) % 3)], bb = fr.e2[static_cast<std::size_t>((i + 1) % 3)],
                 cc = fr.e2[static_cast<std::size_t>(i)];
    const double ab = 0.5 * (aa + bb - cc), det = aa * bb - ab * ab;
    if (det > 1e-14 * aa * bb && cc > 0) {
      fr.icq[static_cast<std::size_t>(i)] = det / cc;
      if (fr.idet == 0) fr.idet = 1 / det;
    }
  }
  return fr;
}

// The fields of frame_of(e2) that corner i's planar update reads (e2, its icq, idet), the same
// values; the others stay 0. Half of frame_of's divisions and no square root, once per update.
FaceFrame planar_frame_of(const EdgeSquares& e2, int i) {
  FaceFrame fr{};
  fr.e2 = e2;
  for (int k = 0; k < 3 && (fr.idet == 0 || k <= i); ++k) {
    const double aa = e2[static_cast<std::size_t>((k + 2) % 3)], bb = e2[static_cast<std::size_t>((k + 1) % 3)],
                 cc = e2[static_cast<std::size_t>(k)];
    const double ab = 0.5 * (aa + bb - cc), det = aa * bb - ab * ab;
    if (det > 1e-14 * aa * bb && cc > 0) {
      if (k == i) fr.icq[static_cast<std::size_t>(i)] = det / cc;
      if (fr.idet == 0) fr.idet = 1 / det;
    }
  }
  return fr;
}

FaceFrame face_frame(const Mesh& m, int f) { return frame_of(edge_squares(m, f)); }

// Every face's squared edge lengths (a third of a frame's memory, 23 MB at 957k faces), on both
// cores: the one level of a mesh too large to subdivide reads them instead of its vertices.
std::vector<EdgeSquares> all_edge_squares(const Mesh& m) {
  std::vector<EdgeSquares> out(static_cast<std::size_t>(m.faces()));
  tbb::parallel_for(tbb::blocked_range<int>(0, m.faces(), 4096), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f < r.end(); ++f) out[static_cast<std::size_t>(f)] = edge_squares(m, f);
  });
  return out;
}

FaceFrames face_frames(const Mesh& m) {
  FaceFrames out(static_cast<std::size_t>(m.faces()));
  tbb::parallel_for(tbb::blocked_range<int>(0, m.faces(), 4096), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f < r.end(); ++f) out[static_cast<std::size_t>(f)] = face_frame(m, f);
  });
  return out;
}

// The planar front of planar_update at corner i of a base face, from its frame. Inlined into the
// march's corner update (its one caller in the inner loop).
[[gnu::always_inline]] inline double planar_update(const FaceFrame& fr, int i, double dA, double dB) {
  const double icq = fr.icq[static_cast<std::size_t>(i)];
  if (icq == 0) return inf;
  const double aa = fr.e2[static_cast<std::size_t>(prev_corner[static_cast<std::size_t>(i)])],
               bb = fr.e2[static_cast<std::size_t>(next_corner[static_cast<std::size_t>(i)])],
               cc = fr.e2[static_cast<std::size_t>(i)];
  const double ab = 0.5 * (aa + bb - cc);
  const double g11 = bb * fr.idet, g12 = -ab * fr.idet, g22 = aa * fr.idet, qa = cc * fr.idet;
  const double gx = g11 * dA + g12 * dB, gy = g12 * dA + g22 * dB;
  const double qb = gx + gy;
  const double qc = dA * gx + dB * gy - 1.0;
  const double disc = qb * qb - qa * qc;
  if (disc < 0) return inf;
  const double p = (qb + std::sqrt(disc)) * icq;
  // alpha = G^-1 (d - p 1) <= 0: the front arrives from inside the angle.
  if (gx - p * (g11 + g12) > 0 || gy - p * (g12 + g22) > 0 || p < std::max(dA, dB)) return inf;
  return p;
}

// For an obtuse corner (C; A, B) of face f: unfold faces across AB, then across the edge the cone
// still crosses, until a vertex falls inside the cone. Returns the vertex and its position.
// With `label` (a signed field marched one side at a time), a vertex on the other side of the
// source is never taken: a geodesic does not cross its source, and each side's march then reads
// only its own side's distances. With `stop`, the edge where the walk left the mesh (a boundary
// edge) is written there.
std::pair<int, Vector2d> unfold(const Mesh& m, const detail::Csr& vertex_faces, int f, const Corner& c,
                                const std::vector<signed char>* label, int side_c, std::array<int, 2>* stop = nullptr) {
  Vector2d A = c.a, B = c.b;
  int ia = c.va, ib = c.vb, face = f;
  for (int depth = 0; depth < 16; ++depth) {
    int g = detail::face_across(m, vertex_faces, face, ia, ib);
    if (g < 0) {
      if (stop) *stop = {ia, ib};
      return {-1, Vector2d::Zero()};
    }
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
  auto made = std::make_unique<Mesh>(detail::midpoint_subdivision(m, t));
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
std::vector<std::pair<int, double>> point_seeds(const Mesh& m, const detail::Csr& vertex_faces, int source, int rings) {
  std::vector<std::pair<int, double>> seeds{{source, 0.0}};
  std::vector<char> seen(static_cast<std::size_t>(m.vertices()), 0);
  seen[static_cast<std::size_t>(source)] = 1;
  std::vector<int> front{source};
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int v : front)
      for (int f : vertex_faces[static_cast<std::size_t>(v)])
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

// One fast-marching solve from (vertex, initial distance) seeds, on m with its faces per vertex. With
// `label` (split_labels; every seed at distance 0) the two sides are marched apart, one core each.
// `frames` are the face frames of the base mesh that m is `shift` times subdivided from; null: m's
// own, computed where they are needed (a single level: a table would be read about once per face).
// A level re-solved after a cut (GeodesicField's dart round): the level's values before the cut
// on this level's vertex ids (a copy takes its original's value) and the vertices whose faces
// changed (the cut's vertices and their neighbours). The march then settles only the vertices whose
// values can change; `resolved` receives how many it settled anew.
struct Prior {
  const Eigen::VectorXd& before;
  const std::vector<char>& changed;
  int* resolved = nullptr;
};

// Indexed 4-ary min-heap on (D[v], v) with decrease-key: each vertex is in it at most once (no
// stale entries), and the settle order is the same as a heap of (distance, vertex) pairs (the keys
// are distinct, so every exact priority queue pops them in one order). Each entry holds its key, so
// the sifts compare without reading D at scattered vertices; push_or_decrease(v) takes D[v] as it
// is then (the caller writes D[v] first). `pos` (#V, -1 outside the heap) is shared by the heaps of
// the two sides (disjoint vertex sets). Inlined into the march, as are its corner updates (forced:
// otherwise GCC outlines them, measured 1-5 % more instructions for a whole hemisphere x2 compile).
class FrontHeap {
 public:
  // Room for every vertex at once (each is in the heap at most once), allocated without being
  // written: the pages the front never reaches are never touched.
  FrontHeap(const Eigen::VectorXd& D, std::vector<int>& pos) : D_(D), pos_(pos), heap_(new Entry[pos.size()]) {}
  bool empty() const { return n_ == 0; }
  int top() const { return heap_[0].v; }
  bool contains(int v) const { return pos_[static_cast<std::size_t>(v)] >= 0; }
  [[gnu::always_inline]] void push_or_decrease(int v) {
    const Entry e{D_[v], v};
    if (pos_[static_cast<std::size_t>(v)] < 0) {
      sift_up(n_++, e);
    } else {
      sift_up(static_cast<std::size_t>(pos_[static_cast<std::size_t>(v)]), e);
    }
  }
  [[gnu::always_inline]] int pop() {
    const int v = heap_[0].v;
    pos_[static_cast<std::size_t>(v)] = -1;
    const Entry last = heap_[--n_];
    if (n_ > 0) sift_from_root(last);
    return v;
  }

 private:
  struct Entry {
    double d;
    int v;
  };
  // With no NaN (the march never makes one a value), a.d == b.d is !(b.d < a.d) once a.d < b.d is
  // false: one ordered compare instead of an equality's two flags.
  [[gnu::always_inline]] static bool less(const Entry& a, const Entry& b) { return a.d < b.d || (!(b.d < a.d) && a.v < b.v); }
  [[gnu::always_inline]] void place(std::size_t i, const Entry& e) { heap_[i] = e, pos_[static_cast<std::size_t>(e.v)] = static_cast<int>(i); }
  // Four children a slot (4 i + 1 .. 4 i + 4): half the levels of a binary heap, so a push or a
  // decrease (the march makes about two a settled vertex) climbs half as far and a pop's hole goes
  // down half as many levels, at three compares a level instead of one. Any exact priority queue
  // pops the distinct keys in one order: the same settle order, the same values.
  static constexpr std::size_t arity = 4;
  // e into slot i or above (slot i free, every entry below it not less than e).
  [[gnu::always_inline]] void sift_up(std::size_t i, const Entry& e) {
    while (i > 0) {
      const std::size_t p = (i - 1) / arity;
      if (!less(e, heap_[p])) break;
      place(i, heap_[p]);
      i = p;
    }
    place(i, e);
  }
  // e into the heap whose root slot is free: the hole goes down to a leaf along the least
  // children, no compare with e on the way, and e climbs back from there (pop() sifts the heap's
  // last entry, which is rarely far from the bottom).
  [[gnu::always_inline]] void sift_from_root(const Entry& e) {
    const std::size_t n = n_;
    std::size_t i = 0;
    for (;;) {
      const std::size_t c = arity * i + 1;
      if (c >= n) break;
      std::size_t best = c;
      if (c + arity <= n) {  // all four: two pairs, then their winners
        const std::size_t x = less(heap_[c + 1], heap_[c]) ? c + 1 : c, y = less(heap_[c + 3], heap_[c + 2]) ? c + 3 : c + 2;
        best = less(heap_[y], heap_[x]) ? y : x;
      } else {
        for (std::size_t k = c + 1; k < n; ++k)
          if (less(heap_[k], heap_[best])) best = k;
      }
      place(i, heap_[best]);
      i = best;
    }
    sift_up(i, e);
  }
  const Eigen::VectorXd& D_;
  std::vector<int>& pos_;
  std::unique_ptr<Entry[]> heap_;
  std::size_t n_ = 0;
};

Eigen::VectorXd march(const Mesh& m, const detail::Csr& vertex_faces, const std::vector<std::pair<int, double>>& seeds,
                      const std::vector<signed char>* label, const FaceFrames* frames, int shift, const Prior* prior = nullptr,
                      const std::vector<EdgeSquares>* squares = nullptr);

Eigen::VectorXd solve(const Level& level, const detail::Csr& vertex_faces, bool point, int rings, const FaceFrames* frames,
                      int shift, const Prior* prior = nullptr, const std::vector<EdgeSquares>* squares = nullptr) {
  std::vector<std::pair<int, double>> seeds;
  if (point) seeds = point_seeds(*level.mesh, vertex_faces, level.sources[0], rings);
  else for (int v : level.sources) seeds.emplace_back(v, 0.0);
  return march(*level.mesh, vertex_faces, seeds, level.label.empty() ? nullptr : &level.label, frames, shift, prior, squares);
}

}  // namespace

namespace {

// Each vertex of the subdivision of a cut mesh (adjacency t, nv vertices; `orig`: each vertex's
// vertex before the cut) -> its vertex in the subdivision of the mesh before the cut (adjacency
// `before`, nv_before vertices): a midpoint is that of the edge between its edge's originals.
std::vector<int> subdivision_origin(const detail::Topology& t, int nv, const std::vector<int>& orig,
                                    const detail::Topology& before, int nv_before) {
  std::vector<int> out(orig.begin(), orig.end());
  out.resize(static_cast<std::size_t>(nv) + t.edges.size());
  for (std::size_t e = 0; e < t.edges.size(); ++e) {
    const int eb = before.find_edge(orig[static_cast<std::size_t>(t.edges[e][0])], orig[static_cast<std::size_t>(t.edges[e][1])]);
    WEAVE_ASSERT(eb >= 0, "a cut mesh's edges are edges of the mesh before the cut");
    out[static_cast<std::size_t>(nv) + e] = nv_before + eb;
  }
  return out;
}

// The vertices whose faces a cut changed on one level: the vertices that share their original with
// another (the cut's two lips) and every vertex of their faces.
std::vector<char> cut_neighbourhood(const Mesh& m, const detail::Csr& vertex_faces, const std::vector<int>& orig, int nv_before) {
  std::vector<int> copies(static_cast<std::size_t>(nv_before), 0);
  for (int o : orig) ++copies[static_cast<std::size_t>(o)];
  std::vector<char> changed(static_cast<std::size_t>(m.vertices()), 0);
  for (int v = 0; v < m.vertices(); ++v)
    if (copies[static_cast<std::size_t>(orig[static_cast<std::size_t>(v)])] > 1)
      for (int f : vertex_faces[static_cast<std::size_t>(v)])
        for (int i = 0; i < 3; ++i) changed[static_cast<std::size_t>(m.F(f, i))] = 1;
  return changed;
}

}  // namespace

struct GeodesicField::State {
  int nv = 0, nv_half = 0, nv_quarter = 0;  // the levels' vertex counts
  bool point = false;
  bool keep = false;  // the levels stay for a re-solve after a cut
  std::vector<int> sources, side;
  bool complete = false, refine = false;
  Eigen::VectorXd coarse, half, quarter, values;  // the levels' unsigned values (empty: not solved)
  Level fine;
  std::optional<detail::Topology> tf;          // h/2's adjacency, derived when h/4 is solved
  const Mesh* base = nullptr;                  // the coarse mesh (the caller's) and its adjacency,
  std::shared_ptr<const detail::Topology> tb;  // for deriving tf
  FaceFrames frames;  // of the coarse mesh, for every level
  std::vector<EdgeSquares> squares;  // of the one level of a mesh too large to subdivide (no frames)
  std::array<int, 3> resolved{-1, -1, -1};

  // detail::mean_edge_length(m) from m's face frames, which hold its edges' lengths: the same
  // square roots of the same sums, added in its order (face by face, edges v0v1, v1v2, v2v0: the
  // edges opposite corners 2, 0, 1), so the same bits without a second pass over the vertices.
  double mean_edge_length(const Mesh& m) const {
    if (frames.size() != static_cast<std::size_t>(m.faces())) return detail::mean_edge_length(m);
    double s = 0;
    for (const FaceFrame& fr : frames) {
      s += fr.e[2];
      s += fr.e[0];
      s += fr.e[1];
    }
    return m.faces() ? s / (3.0 * m.faces()) : 0.0;
  }
  // The field from unsigned level solves: 0 on the sources, >= 0, negated on side < 0.
  void set_values(Eigen::VectorXd D) {
    for (int v : sources) D[v] = 0;
    D = D.cwiseMax(0.0);
    if (!side.empty())
      for (int v = 0; v < nv; ++v) D[v] *= side[static_cast<std::size_t>(v)] < 0 ? -1.0 : 1.0;
    values = std::move(D);
  }
  // Complete: what only the pending level needed goes, unless a re-solve after a cut will read it.
  void done() {
    complete = true;
    fine = {};
    frames = {};
    squares = {};
    if (keep) return;
    tf.reset();
    tb.reset();
    quarter.resize(0);
  }
  // After h and h/2: the Richardson correction |D_{h/2} - D_h| estimates fast marching's own
  // error. Where it is large (steep, strongly curved surfaces such as the triple peak), go one
  // level finer. First-order error: D_h = D + c h + O(h^2), so 2 D_{h/2} - D_h cancels the c h
  // term. While h/4 is pending this is the estimate that finds the interior extrema.
  void decide(const Mesh& m, bool may_refine) {
    const double skip = 2 * mean_edge_length(m);
    double corr = 0;
    int n = 0;
    for (int v = 0; v < nv; ++v)
      if (half[v] > skip) corr += std::abs(half[v] - coarse[v]) / half[v], ++n;
    corr = n ? corr / n : 0;
    refine = corr > refine_above && may_refine;
    set_values(2.0 * half.head(nv) - coarse);
    if (!refine) done();
  }
  // The h/4 level's mesh and faces per vertex, from h/2 (`fine`, subdivided from `base` with
  // adjacency `tb`): h/2's adjacency first, then the two, which read only it, one core each.
  std::pair<Level, detail::Csr> quarter_level() {
    tf.emplace(detail::Topology::of_subdivision(*base, *tb, *fine.mesh));
    nv_quarter = nv_half + static_cast<int>(tf->edges.size());
    std::pair<Level, detail::Csr> out;
    tbb::parallel_invoke([&] { out.first = subdivide(fine, *tf); },
                         [&] { out.second = detail::vertex_face_rows_of_subdivision(*fine.mesh, *tf); });
    return out;
  }
  // One level of the field on a cut mesh: only the region the cut changes is re-solved when the
  // level was solved before the cut (`old`, on `nv_old` vertices; `orig` maps the level's vertices
  // to those before the cut), else the level is solved in full.
  Eigen::VectorXd level_after_cut(int k, const Level& level, const detail::Csr& rows, int rings, const Eigen::VectorXd& old,
                                  const std::vector<int>& orig, int nv_old) {
    // Without face frames (a mesh too large to subdivide) the march computes each face's as it
    // reads it, from the squared edge lengths when they were kept.
    const FaceFrames* fr = frames.empty() ? nullptr : &frames;
    const std::vector<EdgeSquares>* sq = squares.empty() ? nullptr : &squares;
    if (orig.empty() || old.size() != nv_old) return solve(level, rows, point, rings, fr, k, nullptr, sq);
    Eigen::VectorXd before(static_cast<Eigen::Index>(orig.size()));
    for (std::size_t v = 0; v < orig.size(); ++v) before[static_cast<Eigen::Index>(v)] = old[orig[v]];
    const std::vector<char> changed = cut_neighbourhood(*level.mesh, rows, orig, nv_old);
    const Prior prior{before, changed, &resolved[static_cast<std::size_t>(k)]};
    return solve(level, rows, point, rings, fr, k, &prior, sq);
  }
};

GeodesicField::GeodesicField(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side, bool keep_levels)
    : GeodesicField(m, sources, side, nullptr, {}, keep_levels) {}

GeodesicField::GeodesicField(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side,
                             GeodesicField&& before, const std::vector<int>& original)
    : GeodesicField(m, sources, side, before.s_.get(), original, true) {}

GeodesicField::GeodesicField(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side, State* old,
                             const std::vector<int>& original, bool keep_levels)
    : s_(std::make_unique<State>()) {
  WEAVE_ASSERT(!sources.empty(), "the field needs a source");
  WEAVE_ASSERT(side.empty() || side.size() == static_cast<std::size_t>(m.vertices()), "one side per vertex");
  WEAVE_ASSERT(!old || original.size() == static_cast<std::size_t>(m.vertices()), "each vertex's vertex before the cut");
  State& st = *s_;
  st.nv = m.vertices();
  st.point = sources.size() == 1;
  st.keep = keep_levels;
  st.sources = sources;
  st.side = side;
  Level base;
  base.mesh = &m;
  base.sources = sources;
  // The side labels are made while the adjacency (a new mesh's: the source cut's) is built: its
  // serial counting and filling leave a core to them. (The single level's squared edge lengths made
  // then too held 23 MB more beside the build's buffers: a peak of 229-252 MiB instead of 217.)
  std::shared_ptr<const detail::Topology> shared;
  tbb::parallel_invoke([&] { shared = detail::shared_topology(m); },
                       [&] {
                         if (!st.point && !side.empty()) base.label = split_labels(m, sources, side);
                       });
  const detail::Topology& tm = *shared;
  st.base = &m;
  st.tb = shared;
  st.nv_half = st.nv + static_cast<int>(tm.edges.size());
  // After a cut, each level's vertices before the cut (empty: the level is solved in full).
  const std::vector<int> none;
  const std::vector<int>& orig0 = old ? original : none;
  if (4L * m.faces() > richardson_face_limit) {
    // One level: its faces' squared edge lengths (what the march's per-update frames are made
    // from, once a face, on both cores; full frames would take 77 MB at 957k faces) unless it
    // re-solves only near a cut, which reads few faces.
    if (!old) st.squares = all_edge_squares(m);
    st.coarse = st.level_after_cut(0, base, tm.vertex_faces, 2, old ? old->coarse : Eigen::VectorXd(), orig0, old ? old->nv : 0);
    st.set_values(st.coarse);
    st.done();
    if (!st.keep) st.coarse.resize(0);
    return;
  }
  st.frames = face_frames(m);
  const bool may_refine = 16L * m.faces() <= richardson_face_limit;
  const std::vector<int> orig1 = old && old->tb ? subdivision_origin(tm, st.nv, original, *old->tb, old->nv) : none;
  auto half_level = [&] {
    return st.level_after_cut(1, st.fine, detail::vertex_face_rows_of_subdivision(m, tm), 4, old ? old->half : Eigen::VectorXd(),
                              orig1, old ? old->nv_half : 0);
  };
  if (old && old->refine && may_refine) {
    // A dart round on a surface whose field needed h/4: the slit does not change how steep the
    // surface is, so its decision stands and the h level (used only to make it) is not solved.
    // h/2 and h/4 (each marched one side per core when the source splits the surface) run at once.
    st.fine = subdivide(base, tm);
    st.refine = true;
    // h/2 marches on its faces per vertex while its full adjacency (which the next subdivision
    // needs) is derived; h/4, the last level, needs only its faces per vertex.
    tbb::parallel_invoke([&] { st.half = half_level(); },
                         [&] {
                           const auto [finer, rows] = st.quarter_level();
                           const std::vector<int> orig2 =
                               old->tf && !orig1.empty() ? subdivision_origin(*st.tf, st.nv_half, orig1, *old->tf, old->nv_half) : none;
                           st.quarter = st.level_after_cut(2, finer, rows, 8, old->quarter, orig2, old->nv_quarter);
                         });
    finish();
    return;
  }
  // The h solve and the subdivision (mesh and adjacency, as costly as a solve) are independent:
  // one core each. h/2 then needs both.
  tbb::task_group coarse_group;
  coarse_group.run([&] {
    st.coarse = st.level_after_cut(0, base, tm.vertex_faces, 2, old ? old->coarse : Eigen::VectorXd(), orig0, old ? old->nv : 0);
  });
  st.fine = subdivide(base, tm);
  // h/2 marches on its faces per vertex; its full adjacency is derived only if h/4 follows.
  st.half = half_level();
  coarse_group.wait();
  st.decide(m, may_refine);
}

GeodesicField::~GeodesicField() = default;
GeodesicField::GeodesicField(GeodesicField&&) noexcept = default;
GeodesicField& GeodesicField::operator=(GeodesicField&&) noexcept = default;

bool GeodesicField::complete() const { return s_->complete; }
bool GeodesicField::refined() const { return s_->refine; }
const Eigen::VectorXd& GeodesicField::values() const { return s_->values; }
const std::array<int, 3>& GeodesicField::resolved() const { return s_->resolved; }

void GeodesicField::finish() {
  State& st = *s_;
  if (st.complete) return;
  if (st.quarter.size() <= st.nv) {
    const auto [finer, rows] = st.quarter_level();
    st.quarter = solve(finer, rows, st.point, 8, &st.frames, 2);
  }
  st.set_values(2.0 * st.quarter.head(st.nv) - st.half.head(st.nv));
  st.done();
}

Eigen::VectorXd geodesic_distance(const Mesh& m, const std::vector<int>& sources) {
  GeodesicField field(m, sources, {});
  field.finish();
  return field.values();
}

Eigen::VectorXd fast_marching(const Mesh& m, const std::vector<int>& sources) {
  return detail::fast_marching(m, detail::vertex_face_rows(m), sources);
}

Eigen::VectorXd detail::fast_marching(const Mesh& m, const Csr& vertex_faces, const std::vector<int>& sources) {
  std::vector<std::pair<int, double>> seeds;
  for (int s : sources) seeds.emplace_back(s, 0.0);
  const FaceFrames frames = face_frames(m);
  return march(m, vertex_faces, seeds, nullptr, &frames, 0);
}

struct detail::BaseFaceGeometry::Frames {
  FaceFrames of_base;
};

detail::BaseFaceGeometry::BaseFaceGeometry(const Mesh& base)
    : base_(base), frames_(std::make_unique<Frames>(Frames{face_frames(base)})) {}

detail::BaseFaceGeometry::~BaseFaceGeometry() = default;

Eigen::VectorXd detail::BaseFaceGeometry::fast_marching(const Mesh& cut, const Csr& vertex_faces,
                                                        const std::vector<int>& sources) const {
  const int nv = std::min(base_.vertices(), cut.vertices()), nf = base_.faces();
  // The base vertices the cut left in place, bit for bit (a plane cut snaps the ones near the plane onto it).
  std::vector<char> kept(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) {
    bool same = true;
    for (int k = 0; k < 3; ++k) {
      const double a = base_.V(v, k), b = cut.V(v, k);
      same = same && std::memcmp(&a, &b, sizeof a) == 0;
    }
    kept[static_cast<std::size_t>(v)] = same;
  }
  FaceFrames frames(static_cast<std::size_t>(cut.faces()));
  int fb = 0;  // the base face to match next: the cut keeps the base's order
  for (int f = 0; f < cut.faces(); ++f) {
    const int a = cut.F(f, 0), b = cut.F(f, 1), c = cut.F(f, 2);
    const bool old = a < nv && b < nv && c < nv && kept[static_cast<std::size_t>(a)] && kept[static_cast<std::size_t>(b)] &&
                     kept[static_cast<std::size_t>(c)];
    int match = -1;
    if (old) {
      for (int g = fb; g < nf; ++g)
        if (base_.F(g, 0) == a && base_.F(g, 1) == b && base_.F(g, 2) == c) {
          match = g;
          break;
        }
    }
    if (match >= 0) {
      frames[static_cast<std::size_t>(f)] = frames_->of_base[static_cast<std::size_t>(match)];
      fb = match + 1;
    } else {
      if (old) fb = nf;  // not in the base's order: compute the rest (O(F) in all)
      frames[static_cast<std::size_t>(f)] = face_frame(cut, f);
    }
  }
  std::vector<std::pair<int, double>> seeds;
  for (int s : sources) seeds.emplace_back(s, 0.0);
  return march(cut, vertex_faces, seeds, nullptr, &frames, 0);
}

namespace {

template <bool kTable>
Eigen::VectorXd march_impl(const Mesh& m, const detail::Csr& vf, const std::vector<std::pair<int, double>>& seeds,
                           const std::vector<signed char>* label, const FaceFrames* frames, int shift, const Prior* prior,
                           const std::vector<EdgeSquares>* squares) {
  WEAVE_ASSERT(!seeds.empty(), "the field needs a source");
  const int nv = m.vertices(), nf = m.faces();
  WEAVE_ASSERT(shift >= 0 && shift <= 8 && (kTable ? (static_cast<long>(frames->size()) << (2 * shift)) == nf : shift == 0),
               "the face frames are those of the mesh the level was subdivided from");
  auto side_of = [&](int v) { return label ? static_cast<int>((*label)[static_cast<std::size_t>(v)]) : 1; };
  const double sc = std::ldexp(1.0, -shift), is = 1 / sc;  // powers of two: exact
  auto frame = [&](int f) -> std::conditional_t<kTable, const FaceFrame&, FaceFrame> {
    if constexpr (kTable) return (*frames)[static_cast<std::size_t>(f >> (2 * shift))];
    else return squares ? frame_of((*squares)[static_cast<std::size_t>(f)]) : face_frame(m, f);
  };

  // Only the obtuse corners' unfolded vertices are stored, with the reverse links that make an
  // unfolded vertex update the corner when it settles.
  auto tri = [&](int f, int i) { return m.F(f, i); };
  // Corner i of face f in its own plane, C at the origin (for unfolding and the virtual updates).
  auto corner_at = [&](int f, int i) {
    decltype(auto) fr = frame(f);
    Corner c;
    c.va = tri(f, (i + 1) % 3), c.vb = tri(f, (i + 2) % 3);
    const double aa = fr.e2[static_cast<std::size_t>((i + 2) % 3)], bb = fr.e2[static_cast<std::size_t>((i + 1) % 3)];
    const double la = fr.e[static_cast<std::size_t>((i + 2) % 3)];
    const double bx = la > 0 ? 0.5 * (aa + bb - fr.e2[static_cast<std::size_t>(i)]) / la : 0;
    c.a = Vector2d(sc * la, 0);
    c.b = sc * Vector2d(bx, std::sqrt(std::max(0.0, bb - bx * bx)));
    return c;
  };
  // A vertex seeded at distance 0 is never updated: its corners need no unfolding.
  std::vector<char> zero_seed(static_cast<std::size_t>(nv), 0);
  for (auto [sv, d0] : seeds) {
    WEAVE_ASSERT(sv >= 0 && sv < nv, "source vertex out of range");
    if (d0 == 0) zero_seed[static_cast<std::size_t>(sv)] = 1;
  }
  // The obtuse corners that unfold to a vertex, in corner order (3 f + i), found over chunks of
  // faces on both cores; a face's byte says which of its corners unfold.
  struct Virtual {
    int corner, v;
    double len;
    Vector2d pos;
  };
  const int chunks = std::clamp(nf / 4096, 1, 64);
  std::vector<std::vector<Virtual>> found(static_cast<std::size_t>(chunks));
  // A re-solve after a cut: a corner whose unfolding now leaves the mesh across an edge between two
  // changed vertices (the cut's lips) unfolded across the cut before: its vertex changed too.
  std::vector<std::vector<int>> stopped(static_cast<std::size_t>(prior ? chunks : 0));
  std::vector<unsigned char> unf(static_cast<std::size_t>(nf), 0);
  // Obtuse at C: CA . CB = (|CA|^2 + |CB|^2 - |AB|^2) / 2 < 0, a test on the frame alone. With a
  // table, face f's frame is its base face's (f >> 2 shift), so the test is made once per base face
  // (bit i: corner i) and the faces of a base face without an obtuse corner are skipped.
  std::vector<unsigned char> obtuse(kTable ? frames->size() : 0);
  auto obtuse_corners = [](const FaceFrame& fr) {
    unsigned bits = 0;
    for (int i = 0; i < 3; ++i)
      if (fr.e2[static_cast<std::size_t>((i + 2) % 3)] + fr.e2[static_cast<std::size_t>((i + 1) % 3)] - fr.e2[static_cast<std::size_t>(i)] < 0)
        bits |= 1u << i;
    return static_cast<unsigned char>(bits);
  };
  if constexpr (kTable)
    for (std::size_t b = 0; b < obtuse.size(); ++b) obtuse[b] = obtuse_corners((*frames)[b]);
  tbb::parallel_for(0, chunks, [&](int ch) {
    const int f0 = static_cast<int>(static_cast<long>(nf) * ch / chunks), f1 = static_cast<int>(static_cast<long>(nf) * (ch + 1) / chunks);
    for (int f = f0; f < f1; ++f) {
      unsigned bits;
      if constexpr (kTable) {
        bits = obtuse[static_cast<std::size_t>(f >> (2 * shift))];
        if (bits == 0) {  // the rest of this base face's children too
          f = std::min(f1, ((f >> (2 * shift)) + 1) << (2 * shift)) - 1;
          continue;
        }
      } else {
        bits = obtuse_corners(frame(f));
        if (bits == 0) continue;
      }
      for (int i = 0; i < 3; ++i) {
        if (!((bits >> i) & 1u)) continue;
        const int vc = tri(f, i);
        if (zero_seed[static_cast<std::size_t>(vc)]) continue;
        std::array<int, 2> stop{-1, -1};
        auto [vd, p] = unfold(m, vf, f, corner_at(f, i), label, side_of(vc), prior ? &stop : nullptr);
        if (vd < 0) {
          if (prior && stop[0] >= 0 && prior->changed[static_cast<std::size_t>(stop[0])] &&
              prior->changed[static_cast<std::size_t>(stop[1])])
            stopped[static_cast<std::size_t>(ch)].push_back(vc);
          continue;
        }
        found[static_cast<std::size_t>(ch)].push_back({3 * f + i, vd, p.norm(), p});
        unf[static_cast<std::size_t>(f)] |= static_cast<unsigned char>(1 << i);
      }
    }
  });
  std::vector<Virtual> virts;
  for (auto& part : found) virts.insert(virts.end(), part.begin(), part.end());
  std::vector<std::pair<int, int>> dep_pairs;  // (unfolded vertex, corner id)
  dep_pairs.reserve(virts.size());
  for (const Virtual& vt : virts) dep_pairs.emplace_back(vt.v, vt.corner);
  const detail::Csr dependents = detail::Csr::from_pairs(static_cast<std::size_t>(nv), dep_pairs);
  auto virtual_of = [&](int cid) -> const Virtual& {
    return *std::lower_bound(virts.begin(), virts.end(), cid, [](const Virtual& x, int c) { return x.corner < c; });
  };

  // Settling v relaxes the corners of its faces at their two other vertices. Each vertex's faces
  // are kept as records next to one another, in vertex_faces order: the face with v's corner
  // index and whether the two other corners unfold (in the top bits), and those two vertices in
  // face order after v. The march then touches one or two cache lines per settled vertex instead
  // of a face list and a face table at scattered addresses (it is bound by memory latency, not
  // arithmetic).
  struct Ring {
    int fj;      // f | j << 28 | unfold bits << 30 (bit k: corner j + 1 + k unfolds)
    int u1, u2;  // F(f, j + 1), F(f, j + 2) (mod 3)
  };
  WEAVE_ASSERT(nf < (1 << 28), "too many faces for the march's face records");
  // Filled face by face (reading F in order) into each vertex's row, which lists its faces in
  // increasing order as vertex_faces does; on a large mesh the two halves of the faces on one core
  // each: the first half forward from each row's start, the second backward (its faces in
  // decreasing order) from each row's end, so that neither looks for where the halves meet.
  std::vector<Ring, FilledLater<Ring>> ring(vf.items.size());
  auto record = [&](int f, int j, const std::array<int, 3>& c, unsigned u) {
    const int i1 = next_corner[static_cast<std::size_t>(j)], i2 = prev_corner[static_cast<std::size_t>(j)];
    const unsigned bits = ((u >> i1) & 1u) | (((u >> i2) & 1u) << 1);
    return Ring{static_cast<int>(static_cast<unsigned>(f) | static_cast<unsigned>(j) << 28 | bits << 30),
                c[static_cast<std::size_t>(i1)], c[static_cast<std::size_t>(i2)]};
  };
  auto fill_rows = [&](int f0, int f1, int* at) {
    for (int f = f0; f < f1; ++f) {
      const std::array<int, 3> c{tri(f, 0), tri(f, 1), tri(f, 2)};
      const unsigned u = unf[static_cast<std::size_t>(f)];
      for (int j = 0; j < 3; ++j) ring[static_cast<std::size_t>(at[c[static_cast<std::size_t>(j)]]++)] = record(f, j, c, u);
    }
  };
  std::vector<int, FilledLater<int>> fill(vf.start.begin(), vf.start.end() - 1);
  if (nf >= 20000) {
    const int half = nf / 2;
    std::vector<int, FilledLater<int>> end(vf.start.begin() + 1, vf.start.end());
    tbb::parallel_invoke([&] { fill_rows(0, half, fill.data()); },
                         [&] {
                           for (int f = nf - 1; f >= half; --f) {
                             const std::array<int, 3> c{tri(f, 0), tri(f, 1), tri(f, 2)};
                             const unsigned u = unf[static_cast<std::size_t>(f)];
                             for (int j = 2; j >= 0; --j)  // a face twice in a row (a repeated vertex): the same order
                               ring[static_cast<std::size_t>(--end[static_cast<std::size_t>(c[static_cast<std::size_t>(j)])])] = record(f, j, c, u);
                           }
                         });
  } else {
    fill_rows(0, nf, fill.data());
  }
  Eigen::VectorXd D = Eigen::VectorXd::Constant(nv, inf);
  std::vector<char> alive(static_cast<std::size_t>(nv), 0);
  enum class Known { none, a, b };
  constexpr std::integral_constant<Known, Known::none> known_none;
  constexpr std::integral_constant<Known, Known::a> known_a;
  constexpr std::integral_constant<Known, Known::b> known_b;
  // Corner i of face f, whose next two corners are va and vb; `unfolds`: it has an unfolded vertex;
  // `is_alive(v)`: v is settled. `known` (a Known constant): which of va and vb the caller knows to
  // be settled (the vertex the march settles now), whose test is then not made.
  // From kept squared edge lengths (the one level of a mesh too large to subdivide), corner i's
  // update makes only what it reads: an edge's length when that neighbour is settled, the planar
  // frame when both are (the same values as the whole frame).
  auto corner_update = [&](int f, int i, int va, int vb, bool unfolds, auto&& is_alive, auto known) __attribute__((always_inline)) {
    const bool ka = known == Known::a || is_alive(va), kb = known == Known::b || is_alive(vb);
    const double da = D[va], db = D[vb];
    double best = inf;
    const EdgeSquares* e2 = nullptr;
    if constexpr (!kTable) e2 = squares ? &(*squares)[static_cast<std::size_t>(f)] : nullptr;
    if (e2) {
      if (ka) best = std::min(best, da + sc * std::sqrt((*e2)[static_cast<std::size_t>((i + 2) % 3)]));
      if (kb) best = std::min(best, db + sc * std::sqrt((*e2)[static_cast<std::size_t>((i + 1) % 3)]));
    }
    [[maybe_unused]] std::conditional_t<kTable, char, FaceFrame> own;  // the whole frame, made here without a table
    const FaceFrame* fr = nullptr;
    if (!e2) {
      if constexpr (kTable) fr = &frame(f);
      else fr = &(own = frame(f));
      if (ka) best = std::min(best, da + sc * fr->e[static_cast<std::size_t>(prev_corner[static_cast<std::size_t>(i)])]);
      if (kb) best = std::min(best, db + sc * fr->e[static_cast<std::size_t>(next_corner[static_cast<std::size_t>(i)])]);
    }
    const Virtual* vp = unfolds ? &virtual_of(3 * f + i) : nullptr;
    if (vp && is_alive(vp->v)) {
      const Virtual& vt = *vp;
      const Corner c = corner_at(f, i);
      const double dd = D[vt.v];
      best = std::min(best, dd + vt.len);
      if (ka) best = std::min(best, planar_update(c.a, vt.pos, da, dd));
      if (kb) best = std::min(best, planar_update(vt.pos, c.b, dd, db));
    } else if (ka && kb) {
      if (e2) best = std::min(best, sc * planar_update(planar_frame_of(*e2, i), i, da * is, db * is));
      else best = std::min(best, sc * planar_update(*fr, i, da * is, db * is));
    }
    return best;
  };

  // The march of one side (part = +1 or -1, its zero seeds settled beforehand) or of the whole
  // mesh (part = 0). Each side writes only its own vertices' D, alive and pos, and reads only its
  // own and the seeds' (split_labels, unfold): the two sides run at once without sharing a write.
  std::vector<int> pos(static_cast<std::size_t>(nv), -1);
  auto alive_now = [&](int v) { return alive[static_cast<std::size_t>(v)] != 0; };
  // The corners that settling v relaxes, on side `part` (0: all): relax(vertex, face, corner, next
  // two vertices, unfolds, which of the two is v) for the corners of v's faces at their two other
  // vertices, and the corners that unfold to v.
  auto around = [&](int v, int part, auto&& relax) __attribute__((always_inline)) {
    const int k1 = vf.start[static_cast<std::size_t>(v) + 1];
    for (int k = vf.start[static_cast<std::size_t>(v)]; k < k1; ++k) {
      const Ring& r = ring[static_cast<std::size_t>(k)];
      const auto fj = static_cast<unsigned>(r.fj);
      const int f = static_cast<int>(fj & 0x0FFFFFFFu), j = static_cast<int>((fj >> 28) & 3u);
      // The corner at u1 has next corners u2, v; the one at u2 has v, u1.
      const int j1 = next_corner[static_cast<std::size_t>(j)], j2 = prev_corner[static_cast<std::size_t>(j)];
      if (part == 0 || side_of(r.u1) == part) relax(r.u1, f, j1, r.u2, v, (fj >> 30) & 1u, known_b);
      if (part == 0 || side_of(r.u2) == part) relax(r.u2, f, j2, v, r.u1, (fj >> 31) & 1u, known_a);
    }
    for (int cid : dependents[static_cast<std::size_t>(v)]) {
      const int f = cid / 3, i = cid % 3;
      if (part == 0 || side_of(tri(f, i)) == part) relax(tri(f, i), f, i, tri(f, (i + 1) % 3), tri(f, (i + 2) % 3), true, known_none);
    }
  };
  auto run = [&](int part) {
    FrontHeap heap(D, pos);
    // Inlined into `around` (the march's inner loop; it is not by itself).
    auto relax = [&](int vc, int f, int i, int va, int vb, bool unfolds, auto known) __attribute__((always_inline)) {
      if (alive[static_cast<std::size_t>(vc)]) return;
      double d = corner_update(f, i, va, vb, unfolds, alive_now, known);
      if (d < D[vc]) {
        D[vc] = d;
        heap.push_or_decrease(vc);
      }
    };
    if (part == 0) {
      for (auto [s, d0] : seeds)
        if (d0 < D[s]) {
          D[s] = d0;
          heap.push_or_decrease(s);
        }
    } else {
      // The seeds, all at distance 0, settle before any other vertex; settling them all at once
      // gives the same values as one by one (every later corner update sees all of them).
      for (auto [s, d0] : seeds) around(s, part, relax);
    }
    // Only a seed has faces on both sides: every vertex the heap settles has its faces, and the
    // corners unfolded to it, on its own side and the seeds' (settled), so its corners are relaxed
    // without asking each one's side.
    auto relax_around = [&](int v) { around(v, 0, relax); };
    while (!heap.empty()) {
      const int v = heap.pop();
      alive[static_cast<std::size_t>(v)] = 1;
      // The next vertex to settle is known now (unless v's updates overtake it): fetch its face
      // records while v's are processed (the march waits on memory more than it computes).
      if (!heap.empty()) __builtin_prefetch(ring.data() + vf.start[static_cast<std::size_t>(heap.top())]);
      relax_around(v);
    }
  };

  // A re-solve after a cut (`prior`): a vertex that did not change keeps its value from before the
  // cut and is never settled; the changed ones start open. A frozen vertex next to an open one joins
  // the front at its old value and, when its turn comes, is checked: if the updates the full march
  // gives it (its corners relaxed as their vertices settled, replayed in settle order) still make
  // its old value, it stays and relaxes its open neighbours, else it opens with the new value; an
  // update that gives a frozen vertex less than its old value opens it too. The front stops where
  // the new values stop changing the old ones: each vertex it did not reach has the value the full
  // march gives it, since every value it reads is one the full march reads.
  enum : unsigned char { frozen, open, settled, confirmed };
  std::vector<unsigned char> state;
  std::vector<double> seed_at;  // a seed's starting distance, inf elsewhere
  int resolved[2] = {0, 0};
  auto run_local = [&](int part) {
    FrontHeap heap(D, pos);
    const bool split = part != 0;
    // The settle key (D, id); a split march's zero seeds settle at once, before every other vertex.
    auto id_of = [&](int x) { return split && zero_seed[static_cast<std::size_t>(x)] ? -1 : x; };
    double now_d = split ? 0.0 : -inf;
    int now_v = split ? -1 : -2;
    auto key_le = [&](int x, double d, int v) { return D[x] < d || (D[x] == d && id_of(x) <= v); };
    auto known_by = [&](int x, double d, int v) { return state[static_cast<std::size_t>(x)] != open && key_le(x, d, v); };
    auto is_alive = [&](int x) { return known_by(x, now_d, now_v); };
    auto mine = [&](int x) { return part == 0 || side_of(x) == part; };
    auto unfolds_at = [&](int f, int j) { return ((unf[static_cast<std::size_t>(f)] >> j) & 1u) != 0; };
    auto row = [&](int t, auto&& fn) {  // fn(face, corner of t, next two vertices)
      for (int k = vf.start[static_cast<std::size_t>(t)]; k < vf.start[static_cast<std::size_t>(t) + 1]; ++k) {
        const Ring& r = ring[static_cast<std::size_t>(k)];
        const auto fj = static_cast<unsigned>(r.fj);
        fn(static_cast<int>(fj & 0x0FFFFFFFu), static_cast<int>((fj >> 28) & 3u), r.u1, r.u2);
      }
    };
    // The value the full march gives t from its neighbours settled by now.
    std::vector<int> ws;
    auto replay = [&](int t) {
      ws.clear();
      row(t, [&](int f, int j, int u1, int u2) {
        ws.push_back(u1), ws.push_back(u2);
        if (unfolds_at(f, j)) ws.push_back(virtual_of(3 * f + j).v);
      });
      ws.erase(std::remove_if(ws.begin(), ws.end(), [&](int w) { return !is_alive(w); }), ws.end());
      std::sort(ws.begin(), ws.end(), [&](int a, int b) { return D[a] < D[b] || (D[a] == D[b] && id_of(a) < id_of(b)); });
      ws.erase(std::unique(ws.begin(), ws.end()), ws.end());
      double best = seed_at[static_cast<std::size_t>(t)];
      for (int w : ws) {
        const double wd = D[w];
        const int wv = id_of(w);
        auto alive_then = [&](int x) { return known_by(x, wd, wv); };
        row(t, [&](int f, int j, int u1, int u2) {
          const bool u = unfolds_at(f, j);
          if (w == u1 || w == u2 || (u && virtual_of(3 * f + j).v == w))
            best = std::min(best, corner_update(f, j, u1, u2, u, alive_then, known_none));
        });
      }
      return best;
    };
    // x, a frozen vertex that settles after now, joins the front to be checked.
    auto watch = [&](int x) {
      if (mine(x) && state[static_cast<std::size_t>(x)] == frozen && !heap.contains(x) && !key_le(x, now_d, now_v))
        heap.push_or_decrease(x);
    };
    auto watch_around = [&](int t) { around(t, part, [&](int x, int, int, int, int, bool, auto) { watch(x); }); };
    auto open_up = [&](int t, double d) {
      state[static_cast<std::size_t>(t)] = open;
      D[t] = d;
      if (d < inf) heap.push_or_decrease(t);
      watch_around(t);
    };
    // A local re-solve's settled test is a key compare (known_by) that it makes for every vertex: `known` unused.
    auto relax = [&](int vc, int f, int i, int va, int vb, bool unfolds, auto) {
      const unsigned char st = state[static_cast<std::size_t>(vc)];
      if (st == settled || st == confirmed || (st == frozen && key_le(vc, now_d, now_v))) return;
      const double d = corner_update(f, i, va, vb, unfolds, is_alive, known_none);
      if (d >= D[vc]) return;
      if (st == open) {
        D[vc] = d;
        heap.push_or_decrease(vc);
      } else {
        open_up(vc, replay(vc));  // less than before: it changed
      }
    };
    for (int v = 0; v < nv; ++v)
      if (state[static_cast<std::size_t>(v)] == open && mine(v)) {
        if (D[v] < inf) heap.push_or_decrease(v);
        watch_around(v);
      }
    if (split)
      for (auto [s, d0] : seeds) around(s, part, relax);
    while (!heap.empty()) {
      const int v = heap.pop();
      now_d = D[v], now_v = id_of(v);
      if (state[static_cast<std::size_t>(v)] == open) {
        state[static_cast<std::size_t>(v)] = settled;
        ++resolved[part < 0 ? 1 : 0];
        around(v, part, relax);
      } else if (const double d = replay(v); d == D[v]) {
        state[static_cast<std::size_t>(v)] = confirmed;
        around(v, part, relax);
      } else {
        open_up(v, d);
      }
    }
  };
  if (prior) {
    WEAVE_ASSERT(prior->before.size() == nv && prior->changed.size() == static_cast<std::size_t>(nv),
                 "the values before the cut are on this level's vertices");
    D = prior->before;
    state.assign(static_cast<std::size_t>(nv), frozen);
    seed_at.assign(static_cast<std::size_t>(nv), inf);
    for (auto [sv, d0] : seeds) seed_at[static_cast<std::size_t>(sv)] = std::min(seed_at[static_cast<std::size_t>(sv)], d0);
    std::vector<char> changed = prior->changed;
    for (const auto& part : stopped)
      for (int v : part) changed[static_cast<std::size_t>(v)] = 1;
    for (int v = 0; v < nv; ++v)
      if (changed[static_cast<std::size_t>(v)] && !(label && zero_seed[static_cast<std::size_t>(v)])) {
        state[static_cast<std::size_t>(v)] = open;
        D[v] = seed_at[static_cast<std::size_t>(v)];
      }
    if (label) tbb::parallel_invoke([&] { run_local(1); }, [&] { run_local(-1); });
    else run_local(0);
    if (prior->resolved) *prior->resolved = resolved[0] + resolved[1];
  } else if (label) {
    for (auto [s, d0] : seeds) {
      WEAVE_ASSERT(d0 == 0 && (*label)[static_cast<std::size_t>(s)] == 0, "a split march starts from its zero seeds");
      D[s] = 0;
      alive[static_cast<std::size_t>(s)] = 1;
    }
    tbb::parallel_invoke([&] { run(1); }, [&] { run(-1); });
  } else {
    run(0);
  }
  for (int v = 0; v < nv; ++v)
    if (!std::isfinite(D[v]) || D[v] < 0)
      diag::internal_error(__FILE__, __LINE__, fmt::format("geodesic distance not finite at vertex {} of {}", v, nv));
  return D;
}

Eigen::VectorXd march(const Mesh& m, const detail::Csr& vertex_faces, const std::vector<std::pair<int, double>>& seeds,
                      const std::vector<signed char>* label, const FaceFrames* frames, int shift, const Prior* prior,
                      const std::vector<EdgeSquares>* squares) {
  return frames ? march_impl<true>(m, vertex_faces, seeds, label, frames, shift, prior, nullptr)
                : march_impl<false>(m, vertex_faces, seeds, label, frames, shift, prior, squares);
}

}  // namespace

Eigen::VectorXd signed_geodesic_distance(const Mesh& m, const std::vector<int>& sources, const std::vector<int>& side) {
  GeodesicField field(m, sources, side);
  field.finish();
  return field.values();
}

}  // namespace weave::geom
