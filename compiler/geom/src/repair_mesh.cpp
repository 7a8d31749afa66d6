// Mesh repair on import: weld by a hash grid, drop faces without area, drop and renumber unused vertices.
#include "weave/geom/repair_mesh.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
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
  /// For vertex ids 0 .. n - 1, of which at most `capacity` are added.
  CellTable(std::size_t n, std::size_t capacity) : next_(n, -1) {
    std::size_t size = 16;
    int bits = 4;
    while (size < 2 * capacity) size *= 2, ++bits;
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
class Weld {
 public:
  Weld(const Eigen::MatrixXd& V, const std::vector<char>& used, const Eigen::Vector3d& lo, double tol)
      : V_(V), used_(used), lo_(lo), tol2_(tol * tol), reach_(1.01 * tol), per_cell_(1 / (32 * tol)) {}

  /// into[v] for every vertex, in order, `grid` empty; with `slab`, only the vertices v of slab
  /// `mine` (slab[v] == mine), as if the others were not there.
  void all(CellTable& grid, std::vector<int>& into, const std::vector<char>* slab = nullptr, char mine = 0) const {
    const int n = static_cast<int>(V_.rows());
    auto ours = [&](int v) { return !slab || (*slab)[static_cast<std::size_t>(v)] == mine; };
    auto takes_part = [&](int v) { return used_[static_cast<std::size_t>(v)] && ours(v); };
    constexpr int ahead = 16;  // vertices between a prefetch and its look-ups
    std::array<Look, 2 * ahead> ring{};  // vertex v's cells at v % (2 ahead), from v - ahead to v
    auto look = [&](int v) -> Look& { return ring[static_cast<std::size_t>(v % (2 * ahead))]; };
    for (int v = 0; v < std::min(ahead, n); ++v)
      if (takes_part(v)) cells(v, look(v));
    for (int v = 0; v < n; ++v) {
      if (v + ahead < n && takes_part(v + ahead)) {
        Look& a = look(v + ahead);
        cells(v + ahead, a);
        for (std::int64_t x = a.from[0]; x <= a.to[0]; ++x)
          for (std::int64_t y = a.from[1]; y <= a.to[1]; ++y)
            for (std::int64_t z = a.from[2]; z <= a.to[2]; ++z) grid.prefetch({x, y, z});
      }
      if (!ours(v)) continue;
      into[static_cast<std::size_t>(v)] = v;
      if (!used_[static_cast<std::size_t>(v)]) continue;
      const Look& l = look(v);
      const int best = nearest_first(grid, v, l);
      if (best != v) {
        into[static_cast<std::size_t>(v)] = best;  // `best` is its own representative
        continue;
      }
      grid.add(l.own, v);
    }
  }

 private:
  // The cells a vertex looks in: from .. to (own: its own).
  struct Look {
    Cell own, from, to;
  };
  // std::floor's value, inline: the quotients are small (at most the box's diagonal over 32 tol,
  // 31250 cells, plus one). A product by 1 / cell, not a quotient: any index that does not decrease
  // as x grows finds every vertex within tol (the 0.01 tol of reach is far above its rounding).
  std::int64_t index(double x, int c) const {
    const double q = (x - lo_[c]) * per_cell_;
    const auto i = static_cast<std::int64_t>(q);
    return static_cast<double>(i) > q ? i - 1 : i;
  }
  void cells(int v, Look& l) const {
    for (int c = 0; c < 3; ++c) {
      const double x = V_(v, c);
      l.own[static_cast<std::size_t>(c)] = index(x, c);
      l.from[static_cast<std::size_t>(c)] = index(x - reach_, c);
      l.to[static_cast<std::size_t>(c)] = index(x + reach_, c);
    }
  }
  // The least of grid's vertices below v within tol of it, or v.
  int nearest_first(const CellTable& grid, int v, const Look& l) const {
    int best = v;
    for (std::int64_t x = l.from[0]; x <= l.to[0]; ++x)
      for (std::int64_t y = l.from[1]; y <= l.to[1]; ++y)
        for (std::int64_t z = l.from[2]; z <= l.to[2]; ++z)
          for (int w = grid.head({x, y, z}); w >= 0; w = grid.next(w))
            if (w < best && (V_.row(v) - V_.row(w)).squaredNorm() <= tol2_) best = w;
    return best;
  }

  const Eigen::MatrixXd& V_;
  const std::vector<char>& used_;
  Eigen::Vector3d lo_;
  double tol2_, reach_, per_cell_;
};

// weld_map on a large mesh: the used vertices split at a plane across the box's longest axis,
// about half on each side, and each side welded on its own core, in file order, as if the other
// were not there. That is one pass's answer when no vertex has one of the other side's within tol
// (each vertex's candidates are then on its own side, so the representatives are the same by
// induction); such a pair lies within tol of the plane, so only the vertices that close to it are
// compared across. When a pair is found (or too many are that close), one pass over all.
std::vector<int> weld_map(const Eigen::MatrixXd& V, const std::vector<char>& used, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi, double tol) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> into(static_cast<std::size_t>(n));
  const Weld weld(V, used, lo, tol);
  auto one_pass = [&] {
    CellTable grid(static_cast<std::size_t>(n), static_cast<std::size_t>(n));
    weld.all(grid, into);
    return into;
  };
  constexpr int split_above = 100000;
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (hi[c] - lo[c] > hi[axis] - lo[axis]) axis = c;
  const double extent = hi[axis] - lo[axis];
  if (n < split_above || !(extent > 0)) return one_pass();
  // The plane: the edge of 64 bins along the axis where the used vertices' count passes half.
  constexpr int bins = 64;
  std::array<int, bins> count{};
  int total = 0;
  for (int v = 0; v < n; ++v)
    if (used[static_cast<std::size_t>(v)]) {
      ++count[static_cast<std::size_t>(std::clamp(static_cast<int>((V(v, axis) - lo[axis]) / extent * bins), 0, bins - 1))];
      ++total;
    }
  int k = 0;
  for (int below = 0; k < bins - 1 && 2 * (below + count[static_cast<std::size_t>(k)]) <= total; ++k) below += count[static_cast<std::size_t>(k)];
  const double plane = lo[axis] + extent * std::max(k, 1) / bins;
  std::vector<char> slab(static_cast<std::size_t>(n), 0);
  std::array<std::vector<int>, 2> near;  // each side's used vertices within 1.01 tol of the plane
  int on_high = 0;
  for (int v = 0; v < n; ++v) {
    if (!used[static_cast<std::size_t>(v)]) continue;
    const double x = V(v, axis);
    const int side = x >= plane;
    slab[static_cast<std::size_t>(v)] = static_cast<char>(side);
    on_high += side;
    if (std::abs(x - plane) <= 1.01 * tol) near[static_cast<std::size_t>(side)].push_back(v);
  }
  if (near[0].size() * near[1].size() > 1000000) return one_pass();
  for (int a : near[0])
    for (int b : near[1])
      if ((V.row(std::max(a, b)) - V.row(std::min(a, b))).squaredNorm() <= tol * tol) return one_pass();
  tbb::parallel_invoke(
      [&] {
        CellTable grid(static_cast<std::size_t>(n), static_cast<std::size_t>(n - on_high));
        weld.all(grid, into, &slab, 0);
      },
      [&] {
        CellTable grid(static_cast<std::size_t>(n), static_cast<std::size_t>(on_high));
        weld.all(grid, into, &slab, 1);
      });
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
  // The vertices the faces use, marked on both cores (a byte each, not std::vector<bool>'s bits:
  // two cores may mark the same vertex, each byte's store the same value, relaxed atomic).
  std::vector<char> used(static_cast<std::size_t>(nv), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, nf, 65536), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f < r.end(); ++f)
      for (int c = 0; c < 3; ++c) std::atomic_ref<char>(used[static_cast<std::size_t>(m.F(f, c))]).store(1, std::memory_order_relaxed);
  });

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
  const std::vector<int> into = weld_map(m.V, used, lo, hi, tol);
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
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kept.size(), 65536), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k)
      for (int c = 0; c < 3; ++c)
        std::atomic_ref<int>(number[static_cast<std::size_t>(m.F(kept[k], c))]).store(0, std::memory_order_relaxed);
  });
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
