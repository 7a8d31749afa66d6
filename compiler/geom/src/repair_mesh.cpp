// Mesh repair on import: weld by a hash grid, drop faces without area, drop and renumber unused vertices.
#include "weave/geom/repair_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace weave::geom {
namespace {

std::string count(int n, const char* one, const char* many) { return fmt::format("{} {}", n, n == 1 ? one : many); }

using Cell = std::array<std::int64_t, 3>;

// A cell's three indices (each -1 .. 2^21 - 2: the box's diagonal is at most 2^15 cells, see
// weld_map) in one word.
std::uint64_t cell_key(const Cell& c) {
  return static_cast<std::uint64_t>(c[0] + 1) | static_cast<std::uint64_t>(c[1] + 1) << 21 | static_cast<std::uint64_t>(c[2] + 1) << 42;
}

// The grid's occupied cells in one open-addressing table (a power of two, at least twice the
// vertices; 16-byte slots, Fibonacci hashing of the cell's key), each the head of a list of its
// vertices through `next`: no allocation per cell or per vertex (a hash map of vectors was 5.8 s
// of a 957k-face import at load 14).
class CellTable {
 public:
  explicit CellTable(std::size_t n) : next_(n, -1) {
    std::size_t size = 16;
    int bits = 4;
    while (size < 2 * n) size *= 2, ++bits;
    slots_.resize(size);
    shift_ = 64 - bits;
  }
  /// The first vertex of cell c's list (-1 when empty); next(v) follows it.
  int head(const Cell& c) const { return slots_[find(cell_key(c))].head; }
  int next(int v) const { return next_[static_cast<std::size_t>(v)]; }
  /// Asks for cell c's slot ahead of its look-up (the table is larger than the caches: a look-up
  /// is a miss).
  void prefetch(const Cell& c) const { __builtin_prefetch(&slots_[home(cell_key(c))]); }
  void add(const Cell& c, int v) {
    const std::uint64_t key = cell_key(c);
    Slot& s = slots_[find(key)];
    s.key = key;
    next_[static_cast<std::size_t>(v)] = s.head;
    s.head = v;
  }

 private:
  struct Slot {
    std::uint64_t key = 0;
    int head = -1;
  };
  std::size_t home(std::uint64_t key) const { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  std::size_t find(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = home(key);
    while (slots_[i].head >= 0 && slots_[i].key != key) i = (i + 1) & mask;
    return i;
  }
  std::vector<Slot> slots_;
  std::vector<int> next_;
  int shift_ = 60;
};

// For each vertex, the vertex it is welded into (itself when none is within `tol`): the first in
// file order among the vertices within `tol` that are their own representatives (only those enter
// the grid). The grid's cells are 32 tol wide, counted from `lo`, the corner of the used vertices'
// box, so that they stay small integers (tol is at least 1e-6 of the box's diagonal: at most
// 31250 cells along it); the cells a vertex looks in are those meeting its box of half-width
// 1.01 tol: its own, and a neighbour on each axis where it lies within 1.01 tol of a cell's side
// (about 1.2 cells a vertex on average; 8 tol wide, about 2: each look-up is a cache miss).
std::vector<int> weld_map(const Eigen::MatrixXd& V, const std::vector<bool>& used, const Eigen::Vector3d& lo, double tol) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> into(static_cast<std::size_t>(n));
  CellTable grid(static_cast<std::size_t>(n));
  const double tol2 = tol * tol, cell = 32 * tol, reach = 1.01 * tol, per_cell = 1 / cell;
  // std::floor's value, inline: the quotients are small (at most the box's diagonal over 32 tol,
  // 31250 cells, plus one). A product by 1 / cell, not a quotient: any index that does not decrease
  // as x grows finds every vertex within tol (the 0.01 tol of reach is far above its rounding).
  auto index = [&](double x, int c) {
    const double q = (x - lo[c]) * per_cell;
    const auto i = static_cast<std::int64_t>(q);
    return static_cast<double>(i) > q ? i - 1 : i;
  };
  // The cells a vertex looks in: from .. to (own: its own), made once, when it is prefetched.
  struct Look {
    Cell own, from, to;
  };
  auto cells = [&](int v, Look& l) {
    for (int c = 0; c < 3; ++c) {
      const double x = V(v, c);
      l.own[static_cast<std::size_t>(c)] = index(x, c);
      l.from[static_cast<std::size_t>(c)] = index(x - reach, c);
      l.to[static_cast<std::size_t>(c)] = index(x + reach, c);
    }
  };
  constexpr int ahead = 16;  // vertices between a prefetch and its look-ups
  std::array<Look, 2 * ahead> ring{};  // vertex v's cells at v % (2 ahead), from v - ahead to v
  auto look = [&](int v) -> Look& { return ring[static_cast<std::size_t>(v % (2 * ahead))]; };
  for (int v = 0; v < std::min(ahead, n); ++v)
    if (used[static_cast<std::size_t>(v)]) cells(v, look(v));
  for (int v = 0; v < n; ++v) {
    into[static_cast<std::size_t>(v)] = v;
    if (v + ahead < n && used[static_cast<std::size_t>(v + ahead)]) {
      Look& a = look(v + ahead);
      cells(v + ahead, a);
      for (std::int64_t x = a.from[0]; x <= a.to[0]; ++x)
        for (std::int64_t y = a.from[1]; y <= a.to[1]; ++y)
          for (std::int64_t z = a.from[2]; z <= a.to[2]; ++z) grid.prefetch({x, y, z});
    }
    if (!used[static_cast<std::size_t>(v)]) continue;
    const Look& l = look(v);
    int best = v;
    for (std::int64_t x = l.from[0]; x <= l.to[0]; ++x)
      for (std::int64_t y = l.from[1]; y <= l.to[1]; ++y)
        for (std::int64_t z = l.from[2]; z <= l.to[2]; ++z)
          for (int w = grid.head({x, y, z}); w >= 0; w = grid.next(w))
            if (w < best && (V.row(v) - V.row(w)).squaredNorm() <= tol2) best = w;
    if (best != v) {
      into[static_cast<std::size_t>(v)] = best;  // `best` is its own representative
      continue;
    }
    grid.add(l.own, v);
  }
  return into;
}

}  // namespace

std::string MeshRepairs::describe() const {
  std::vector<std::string> parts;
  if (unused_vertices) parts.push_back("dropped " + count(unused_vertices, "unused vertex", "unused vertices"));
  if (welded_vertices)
    parts.push_back(fmt::format("welded {} (within {:.3g} mm)",
                                count(welded_vertices, "coincident vertex", "coincident vertices"), weld_tolerance_mm));
  if (zero_area_faces) parts.push_back("dropped " + count(zero_area_faces, "zero-area face", "zero-area faces"));
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
  return out;
}

RepairedMesh repair_mesh(MeshFile file) {
  RepairedMesh out;
  Mesh& m = file.mesh;
  const int nv = m.vertices(), nf = m.faces();
  std::vector<bool> used(static_cast<std::size_t>(nv), false);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) used[static_cast<std::size_t>(m.F(f, c))] = true;

  // The used vertices' box on both cores (a minimum and a maximum: the same whatever the split).
  using Box = std::pair<Eigen::Vector3d, Eigen::Vector3d>;
  const auto [lo, hi] = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, nv, 16384), Box{Eigen::Vector3d::Constant(HUGE_VAL), Eigen::Vector3d::Constant(-HUGE_VAL)},
      [&](const tbb::blocked_range<int>& r, Box b) {
        for (int v = r.begin(); v < r.end(); ++v)
          if (used[static_cast<std::size_t>(v)]) {
            b.first = b.first.cwiseMin(m.vertex(v));
            b.second = b.second.cwiseMax(m.vertex(v));
          }
        return b;
      },
      [](const Box& a, const Box& b) { return Box{a.first.cwiseMin(b.first), a.second.cwiseMax(b.second)}; });
  const double diagonal = nf > 0 ? (hi - lo).norm() : 0.0;
  const double tol = std::max(1e-6 * diagonal, 1e-9);
  out.repairs.weld_tolerance_mm = tol;
  const std::vector<int> into = weld_map(m.V, used, lo, tol);
  for (int v = 0; v < nv; ++v) out.repairs.welded_vertices += used[static_cast<std::size_t>(v)] && into[static_cast<std::size_t>(v)] != v;

  // Faces: welded, then those without area dropped (check_surface's degeneracy test), each face on
  // its own (both cores), then the kept ones listed in file order.
  std::vector<char> flat(static_cast<std::size_t>(nf));
  tbb::parallel_for(tbb::blocked_range<int>(0, nf, 16384), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f < r.end(); ++f) {
      const int a = into[static_cast<std::size_t>(m.F(f, 0))], b = into[static_cast<std::size_t>(m.F(f, 1))],
                c = into[static_cast<std::size_t>(m.F(f, 2))];
      bool no_area = a == b || b == c || a == c;
      if (!no_area) {
        const Eigen::Vector3d pa = m.vertex(a), pb = m.vertex(b), pc = m.vertex(c);
        const double lmax = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
        no_area = (pb - pa).cross(pc - pa).norm() <= 1e-10 * lmax;
      }
      flat[static_cast<std::size_t>(f)] = no_area;
      if (!no_area) m.F.row(f) << a, b, c;
    }
  });
  std::vector<int> kept;
  kept.reserve(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    if (flat[static_cast<std::size_t>(f)]) ++out.repairs.zero_area_faces;
    else kept.push_back(f);
  }

  // Vertices: those the kept faces use, renumbered in file order.
  std::vector<int> number(static_cast<std::size_t>(nv), -1);
  for (const int f : kept)
    for (int c = 0; c < 3; ++c) number[static_cast<std::size_t>(m.F(f, c))] = 0;
  int next = 0;
  for (int v = 0; v < nv; ++v)
    if (number[static_cast<std::size_t>(v)] == 0) number[static_cast<std::size_t>(v)] = next++;
  // Dropped and not welded: unused in the file, or used only by dropped faces.
  out.repairs.unused_vertices = nv - next - out.repairs.welded_vertices;

  if (out.repairs.any()) {
    Mesh r;
    r.V.resize(next, 3);
    for (int v = 0; v < nv; ++v)
      if (number[static_cast<std::size_t>(v)] >= 0) r.V.row(number[static_cast<std::size_t>(v)]) = m.V.row(v);
    r.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
    std::vector<int> lines;
    lines.reserve(kept.size());
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const int f = kept[k];
      for (int c = 0; c < 3; ++c) r.F(static_cast<Eigen::Index>(k), c) = number[static_cast<std::size_t>(m.F(f, c))];
      if (static_cast<std::size_t>(f) < file.face_line.size()) lines.push_back(file.face_line[static_cast<std::size_t>(f)]);
    }
    file.mesh = std::move(r);
    if (!file.face_line.empty()) file.face_line = std::move(lines);
  }
  out.file = std::move(file);
  return out;
}

}  // namespace weave::geom
