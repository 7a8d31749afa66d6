// Edge and boundary adjacency of an indexed triangle mesh.
#include "topology.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>

#include <Eigen/Geometry>
#include <tbb/parallel_invoke.h>

namespace weave::geom::detail {

Csr Csr::from_pairs(std::size_t rows, const std::vector<std::pair<int, int>>& pairs) {
  Csr c;
  c.start.assign(rows + 1, 0);
  for (auto [r, x] : pairs) ++c.start[static_cast<std::size_t>(r) + 1];
  for (std::size_t i = 0; i < rows; ++i) c.start[i + 1] += c.start[i];
  c.items.resize(pairs.size());
  std::vector<int> fill(c.start.begin(), c.start.end() - 1);
  for (auto [r, x] : pairs) c.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(r)]++)] = x;
  return c;
}

namespace {

// The kept topologies, most recently used first, each with the mesh it belongs to.
struct Entry {
  Eigen::MatrixXi F;
  int nv = -1;
  std::shared_ptr<const Topology> topology;
};
std::mutex lock;
std::vector<Entry> entries;

}  // namespace

std::shared_ptr<const Topology> shared_topology(const Mesh& m) {
  // A few meshes, not one: `source = auto` finishes its finalists on parallel threads, each on its
  // own cut mesh, and with one entry they evicted each other's topology between passes (each
  // finalist built its cut mesh's up to three times).
  constexpr std::size_t kept = 4;
  constexpr Eigen::Index kept_faces = 400000;  // older entries only while all together stay this small (the 957k-face row keeps one)
  // Keeps the entries that may stay beside `faces` faces more recently used: the first while all
  // together stay within kept_faces, at most kept in all.
  auto trim = [&](Eigen::Index faces, std::size_t first) {
    std::size_t keep = first;
    while (keep < entries.size() && keep < kept && faces + entries[keep].F.rows() <= kept_faces) faces += entries[keep++].F.rows();
    entries.resize(keep);
  };
  {
    const std::lock_guard<std::mutex> hold(lock);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Entry& e = entries[i];
      if (e.nv == m.vertices() && e.F.rows() == m.F.rows() && e.F.cols() == m.F.cols() &&
          std::equal(e.F.data(), e.F.data() + e.F.size(), m.F.data())) {
        std::rotate(entries.begin(), entries.begin() + static_cast<std::ptrdiff_t>(i), entries.begin() + static_cast<std::ptrdiff_t>(i) + 1);
        return entries.front().topology;
      }
    }
    // The entries that cannot stay beside the new one go before it is built, not after: on a large
    // mesh the old topology and the new were both held while the new was built (the 957k-face row's peak).
    if (entries.size() >= kept) entries.resize(kept - 1);
    trim(m.F.rows(), 0);
  }
  // Built outside the lock: the build runs on both cores, and a TBB thread that waits inside it may
  // take another task that asks for a topology (auto's finalists): under the lock that deadlocks.
  auto built = std::make_shared<const Topology>(m);
  const std::lock_guard<std::mutex> hold(lock);
  entries.insert(entries.begin(), Entry{m.F, m.vertices(), built});
  trim(m.F.rows(), 1);
  return built;
}

void forget_shared_topologies() {
  std::vector<Entry> gone;
  {
    const std::lock_guard<std::mutex> hold(lock);
    gone.swap(entries);
  }
  // Freed here, outside the lock.
}

Topology::Topology(const Mesh& m) {
  const int nv = m.vertices(), nf = m.faces();
  const auto snv = static_cast<std::size_t>(nv);
  face_edges.resize(nf, 3);
  // Corner records r = 3 f + i, bucketed by the lower vertex of the opposite edge; each
  // bucket entry packs (higher vertex, record) in 64 bits so that sorting it groups edges.
  // On a large mesh the faces in two halves, one core each, counted and filled with a counter per
  // half (the second half's records of a bucket after the first's); a bucket is sorted below, so
  // its records' order before does not matter anyway.
  const bool both = nf >= 20000;
  const int fmid = both ? nf / 2 : nf;
  std::vector<int> start(snv + 1, 0);
  std::vector<int> low(snv, 0), high(both ? snv : 0, 0);  // records per bucket of each half, then where each fills
  auto count = [&](int f0, int f1, std::vector<int>& c) {
    for (int f = f0; f < f1; ++f)
      for (int i = 0; i < 3; ++i) ++c[static_cast<std::size_t>(std::min(m.F(f, (i + 1) % 3), m.F(f, (i + 2) % 3)))];
  };
  if (both) tbb::parallel_invoke([&] { count(0, fmid, low); }, [&] { count(fmid, nf, high); });
  else count(0, nf, low);
  for (std::size_t v = 0; v < snv; ++v) {
    const int n0 = low[v];
    start[v + 1] = start[v] + n0 + (both ? high[v] : 0);
    low[v] = start[v];
    if (both) high[v] = start[v] + n0;
  }
  // Every record is written before it is read: not zeroed (23 MB at 957k faces).
  const std::size_t records = static_cast<std::size_t>(nf) * 3;
  const std::unique_ptr<std::uint64_t[]> packed(new std::uint64_t[records]);
  auto place = [&](int f0, int f1, std::vector<int>& fill) {
    for (int f = f0; f < f1; ++f)
      for (int i = 0; i < 3; ++i) {
        int a = m.F(f, (i + 1) % 3), b = m.F(f, (i + 2) % 3);
        packed[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] =
            (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::max(a, b))) << 32) | static_cast<std::uint32_t>(3 * f + i);
      }
  };
  if (both) tbb::parallel_invoke([&] { place(0, fmid, low); }, [&] { place(fmid, nf, high); });
  else place(0, nf, low);
  std::vector<int>().swap(low);
  std::vector<int>().swap(high);
  // Each bucket sorted (insertion sort: a few entries) and its distinct higher vertices counted,
  // then the edges written in bucket order: every record is one item of edge_faces, at its place in
  // `packed`. The vertex range in two halves, one core each on a large mesh: the second half's
  // edges are numbered after the first's.
  auto sort_and_count = [&](int v0, int v1) {
    int n = 0;
    for (int lo = v0; lo < v1; ++lo) {
      std::uint64_t* first = packed.get() + start[static_cast<std::size_t>(lo)];
      std::uint64_t* last = packed.get() + start[static_cast<std::size_t>(lo) + 1];
      if (last - first > 16) {
        std::sort(first, last);
      } else {
        for (std::uint64_t* i = first + 1; i < last; ++i)
          for (std::uint64_t* j = i; j > first && *j < *(j - 1); --j) std::swap(*j, *(j - 1));
      }
      for (const std::uint64_t* it = first; it != last; ++it) n += it == first || (*it >> 32) != (*(it - 1) >> 32);
    }
    return n;
  };
  edge_faces.items.resize(records);
  auto emit = [&](int v0, int v1, int e) {
    for (int lo = v0; lo < v1; ++lo) {
      const auto k0 = static_cast<std::size_t>(start[static_cast<std::size_t>(lo)]), k1 = static_cast<std::size_t>(start[static_cast<std::size_t>(lo) + 1]);
      for (std::size_t k = k0; k < k1; ++k) {
        const int hi = static_cast<int>(packed[k] >> 32), r = static_cast<int>(packed[k] & 0xffffffffu);
        if (k == k0 || hi != static_cast<int>(packed[k - 1] >> 32)) {
          edges[static_cast<std::size_t>(e)] = {lo, hi};
          edge_faces.start[static_cast<std::size_t>(e)] = static_cast<int>(k);
          ++e;
        }
        face_edges(r / 3, r % 3) = e - 1;
        edge_faces.items[k] = r / 3;
      }
    }
  };
  const int mid = both ? nv / 2 : nv;
  int n0 = 0, n1 = 0;
  if (both) tbb::parallel_invoke([&] { n0 = sort_and_count(0, mid); }, [&] { n1 = sort_and_count(mid, nv); });
  else n0 = sort_and_count(0, nv);
  edges.resize(static_cast<std::size_t>(n0 + n1));
  edge_faces.start.assign(edges.size() + 1, static_cast<int>(records));
  if (both) tbb::parallel_invoke([&] { emit(0, mid, 0); }, [&] { emit(mid, nv, n0); });
  else emit(0, nv, 0);
  if (edges.empty()) edge_faces.start = {0};
  vertex_rows(m);
}

Mesh midpoint_subdivision(const Mesh& m, const Topology& t) {
  const int nv = m.vertices(), ne = static_cast<int>(t.edges.size());
  Mesh s;
  s.V.resize(nv + ne, 3);
  s.V.topRows(nv) = m.V;
  for (int e = 0; e < ne; ++e)
    s.V.row(nv + e) = 0.5 * (m.V.row(t.edges[static_cast<std::size_t>(e)][0]) + m.V.row(t.edges[static_cast<std::size_t>(e)][1]));
  s.F.resize(4 * m.faces(), 3);
  for (int f = 0; f < m.faces(); ++f) {
    // face_edges(f, i) is opposite corner i.
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ea = nv + t.face_edges(f, 0), eb = nv + t.face_edges(f, 1), ec = nv + t.face_edges(f, 2);
    s.F.row(4 * f + 0) << a, ec, eb;
    s.F.row(4 * f + 1) << ec, b, ea;
    s.F.row(4 * f + 2) << eb, ea, c;
    s.F.row(4 * f + 3) << ea, eb, ec;
  }
  return s;
}

Csr vertex_face_rows(const Mesh& m) {
  const int nf = m.faces();
  const auto snv = static_cast<std::size_t>(m.vertices());
  Csr out;
  out.start.assign(snv + 1, 0);
  out.items.resize(static_cast<std::size_t>(nf) * 3);
  auto count = [&](int f0, int f1, int* c) {
    for (int f = f0; f < f1; ++f)
      for (int i = 0; i < 3; ++i) ++c[m.F(f, i)];
  };
  auto place = [&](int f0, int f1, int* fill) {
    for (int f = f0; f < f1; ++f)
      for (int i = 0; i < 3; ++i) out.items[static_cast<std::size_t>(fill[m.F(f, i)]++)] = f;
  };
  if (nf < 20000) {
    count(0, nf, out.start.data() + 1);
    for (std::size_t v = 0; v < snv; ++v) out.start[v + 1] += out.start[v];
    std::vector<int> fill(out.start.begin(), out.start.end() - 1);
    place(0, nf, fill.data());
    return out;
  }
  // Two halves of the faces, one core each, counted and placed with a counter per half: a row
  // holds the first half's faces, then the second half's, each in increasing order (what one pass
  // in face order makes).
  const int mid = nf / 2;
  std::vector<int> low(snv, 0), high(snv, 0);
  tbb::parallel_invoke([&] { count(0, mid, low.data()); }, [&] { count(mid, nf, high.data()); });
  for (std::size_t v = 0; v < snv; ++v) {
    out.start[v + 1] = out.start[v] + low[v] + high[v];
    high[v] = out.start[v] + low[v];
    low[v] = out.start[v];
  }
  tbb::parallel_invoke([&] { place(0, mid, low.data()); }, [&] { place(mid, nf, high.data()); });
  return out;
}

Csr vertex_face_rows_of_subdivision(const Mesh& m, const Topology& t) {
  const int nv = m.vertices(), ne = static_cast<int>(t.edges.size());
  Csr out;
  out.start.assign(static_cast<std::size_t>(nv + ne) + 1, 0);
  for (int v = 0; v < nv; ++v)
    out.start[static_cast<std::size_t>(v) + 1] = out.start[static_cast<std::size_t>(v)] + static_cast<int>(t.vertex_faces[static_cast<std::size_t>(v)].size());
  for (int e = 0; e < ne; ++e)
    out.start[static_cast<std::size_t>(nv + e) + 1] =
        out.start[static_cast<std::size_t>(nv + e)] + 3 * static_cast<int>(t.edge_faces[static_cast<std::size_t>(e)].size());
  out.items.resize(static_cast<std::size_t>(out.start.back()));
  auto corner = [&](int f, int v) { return m.F(f, 0) == v ? 0 : m.F(f, 1) == v ? 1 : 2; };
  tbb::parallel_invoke(
      [&] {
        for (int v = 0; v < nv; ++v) {
          auto k = static_cast<std::size_t>(out.start[static_cast<std::size_t>(v)]);
          for (int f : t.vertex_faces[static_cast<std::size_t>(v)]) out.items[k++] = 4 * f + corner(f, v);
        }
      },
      [&] {
        for (int e = 0; e < ne; ++e) {
          auto k = static_cast<std::size_t>(out.start[static_cast<std::size_t>(nv + e)]);
          for (int f : t.edge_faces[static_cast<std::size_t>(e)]) {
            const int i = t.face_edges(f, 0) == e ? 0 : t.face_edges(f, 1) == e ? 1 : 2;  // e is opposite corner i
            const int a = (i + 1) % 3, b = (i + 2) % 3;
            out.items[k++] = 4 * f + std::min(a, b);
            out.items[k++] = 4 * f + std::max(a, b);
            out.items[k++] = 4 * f + 3;
          }
        }
      });
  return out;
}

void Topology::vertex_rows(const Mesh& m) {
  const auto snv = static_cast<std::size_t>(m.vertices());
  const int nf = m.faces();
  // Vertex -> faces and vertex -> edges rows, counted then filled in place (no pair arrays);
  // independent, so one core each on a large mesh.
  auto faces_rows = [&] { vertex_faces = vertex_face_rows(m); };
  auto edges_rows = [&] {
    vertex_edges.start.assign(snv + 1, 0);
    for (const auto& ed : edges) ++vertex_edges.start[static_cast<std::size_t>(ed[0]) + 1], ++vertex_edges.start[static_cast<std::size_t>(ed[1]) + 1];
    for (std::size_t v = 0; v < snv; ++v) vertex_edges.start[v + 1] += vertex_edges.start[v];
    vertex_edges.items.resize(edges.size() * 2);
    {
      std::vector<int> fill(vertex_edges.start.begin(), vertex_edges.start.end() - 1);
      for (std::size_t e = 0; e < edges.size(); ++e) {
        vertex_edges.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(edges[e][0])]++)] = static_cast<int>(e);
        vertex_edges.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(edges[e][1])]++)] = static_cast<int>(e);
      }
    }
  };
  if (nf >= 20000) {
    tbb::parallel_invoke(faces_rows, edges_rows);
  } else {
    faces_rows();
    edges_rows();
  }
}

Topology Topology::of_subdivision(const Mesh& coarse, const Topology& t, const Mesh& fine) {
  const int nv = coarse.vertices(), nf = coarse.faces(), ne = static_cast<int>(t.edges.size());
  Topology s;
  s.face_edges.resize(4 * nf, 3);
  auto corner = [&](int f, int v) {
    for (int i = 0; i < 3; ++i)
      if (coarse.F(f, i) == v) return i;
    return -1;
  };
  // Fine face 4f + k, corner i: the edge opposite it. Half edges first (lower vertex a coarse
  // vertex, higher the midpoint: by coarse vertex, then by coarse edge, as vertex_edges lists
  // them; 2 ne of them), then the edges between two midpoints (by the lower midpoint, then the
  // higher). The two kinds fill their own rows and different entries of face_edges (a half edge is
  // opposite a corner child's corner other than its own, a midpoint edge the corner child's own
  // corner and the centre's), so on a large mesh they are made one core each and then joined.
  struct Rows {
    std::vector<std::array<int, 2>> edges;
    std::vector<int> items, start{0};  // each row's end in items (its start, for the first)
    int add_edge(int lo, int hi) {
      edges.push_back({lo, hi});
      return static_cast<int>(edges.size()) - 1;
    }
    void close_row() { start.push_back(static_cast<int>(items.size())); }
  };
  Rows half, mid;
  auto half_edges = [&] {
    // Room for the midpoint edges too, joined after these.
    half.edges.reserve(static_cast<std::size_t>(2 * ne + 3 * nf));
    half.items.reserve(2 * t.edge_faces.items.size() + static_cast<std::size_t>(6 * nf));
    half.start.reserve(static_cast<std::size_t>(2 * ne + 3 * nf) + 1);
    for (int v = 0; v < nv; ++v)
      for (int e : t.vertex_edges[static_cast<std::size_t>(v)]) {
        const int id = half.add_edge(v, nv + e);
        for (int f : t.edge_faces[static_cast<std::size_t>(e)]) {
          const int k = corner(f, v);  // the corner child of v in f holds this half edge
          half.items.push_back(4 * f + k);
          // e is opposite coarse corner i. Children 0 = (a, ec, eb), 1 = (ec, b, ea), 2 = (eb, ea, c)
          // (ea the midpoint opposite a, ...): the half edge from corner k to the midpoint opposite
          // corner i is opposite the child's corner i.
          const int i = t.face_edges(f, (k + 1) % 3) == e ? (k + 1) % 3 : (k + 2) % 3;
          s.face_edges(4 * f + k, i) = id;
        }
        half.close_row();
      }
  };
  bool shared_pair = false;  // two faces share two edges: the derivation does not hold
  auto midpoint_edges = [&] {
    mid.edges.reserve(static_cast<std::size_t>(3 * nf));
    mid.items.reserve(static_cast<std::size_t>(6 * nf));
    mid.start.reserve(static_cast<std::size_t>(3 * nf) + 1);
    for (int e = 0; e < ne; ++e) {
      // Midpoints joined to the midpoint of e: the other two edges of each face on e.
      std::array<std::array<int, 3>, 4> next{};  // (other edge, face, corner between them)
      int n = 0;
      for (int f : t.edge_faces[static_cast<std::size_t>(e)]) {
        int i = 0;
        while (i < 3 && t.face_edges(f, i) != e) ++i;
        for (int j : {(i + 1) % 3, (i + 2) % 3}) {
          const int o = t.face_edges(f, j);
          if (o > e && n < 4) next[static_cast<std::size_t>(n++)] = {o, f, 3 - i - j};
        }
      }
      for (int q = 1; q < n; ++q)  // at most four: insertion sort
        for (int r = q; r > 0 && next[static_cast<std::size_t>(r)] < next[static_cast<std::size_t>(r - 1)]; --r)
          std::swap(next[static_cast<std::size_t>(r)], next[static_cast<std::size_t>(r - 1)]);
      for (int q = 0; q < n; ++q) {
        const auto [o, f, k] = next[static_cast<std::size_t>(q)];
        if (q > 0 && next[static_cast<std::size_t>(q - 1)][0] == o) {
          shared_pair = true;
          return;
        }
        const int id = 2 * ne + mid.add_edge(nv + e, nv + o);  // after the 2 ne half edges
        mid.items.push_back(4 * f + k);  // the corner child of k, opposite its corner k
        mid.items.push_back(4 * f + 3);  // the centre, opposite its corner k
        mid.close_row();
        s.face_edges(4 * f + k, k) = id;
        s.face_edges(4 * f + 3, k) = id;
      }
    }
  };
  if (4L * nf >= 20000) {
    tbb::parallel_invoke(half_edges, midpoint_edges);
  } else {
    half_edges();
    midpoint_edges();
  }
  if (shared_pair) return Topology(fine);
  s.edges = std::move(half.edges);
  s.edges.insert(s.edges.end(), mid.edges.begin(), mid.edges.end());
  s.edge_faces.items = std::move(half.items);
  s.edge_faces.start = std::move(half.start);
  const int base = static_cast<int>(s.edge_faces.items.size());
  s.edge_faces.items.insert(s.edge_faces.items.end(), mid.items.begin(), mid.items.end());
  for (std::size_t r = 1; r < mid.start.size(); ++r) s.edge_faces.start.push_back(base + mid.start[r]);
  s.vertex_rows(fine);
  return s;
}

int Topology::find_edge(int a, int b) const {
  for (int e : vertex_edges[static_cast<std::size_t>(a)]) {
    const auto& ed = edges[static_cast<std::size_t>(e)];
    if ((ed[0] == a && ed[1] == b) || (ed[0] == b && ed[1] == a)) return e;
  }
  return -1;
}

int Topology::opposite_face(int e, int f) const {
  auto fs = edge_faces[static_cast<std::size_t>(e)];
  if (fs.size() != 2) return -1;
  return fs[0] == f ? fs[1] : fs[0];
}

int face_across(const Mesh& m, const Csr& vertex_faces, int f, int a, int b) {
  int across = -1, n = 0;
  for (int g : vertex_faces[static_cast<std::size_t>(a)])
    if (g != f && (m.F(g, 0) == b || m.F(g, 1) == b || m.F(g, 2) == b)) across = g, ++n;
  return n == 1 ? across : -1;
}

std::vector<char> boundary_vertices(const Mesh& m, const Topology& t) {
  std::vector<char> on(static_cast<std::size_t>(m.vertices()), 0);
  for (std::size_t e = 0; e < t.edges.size(); ++e)
    if (t.edge_faces[e].size() == 1) on[static_cast<std::size_t>(t.edges[e][0])] = on[static_cast<std::size_t>(t.edges[e][1])] = 1;
  return on;
}

std::vector<std::vector<int>> boundary_loops(const Mesh& m, const Topology& t) {
  // next[a] = b for each boundary halfedge a->b in face orientation.
  std::vector<int> next(static_cast<std::size_t>(m.vertices()), -1);
  for (std::size_t e = 0; e < t.edges.size(); ++e) {
    if (t.edge_faces[e].size() != 1) continue;
    int f = t.edge_faces[e][0];
    for (int i = 0; i < 3; ++i) {
      int a = m.F(f, i), b = m.F(f, (i + 1) % 3);
      if ((a == t.edges[e][0] && b == t.edges[e][1]) || (a == t.edges[e][1] && b == t.edges[e][0]))
        next[static_cast<std::size_t>(a)] = b;
    }
  }
  std::vector<std::vector<int>> loops;
  std::vector<char> seen(next.size(), 0);
  for (std::size_t s = 0; s < next.size(); ++s) {
    if (next[s] < 0 || seen[s]) continue;
    std::vector<int> loop;
    int v = static_cast<int>(s);
    while (v >= 0 && !seen[static_cast<std::size_t>(v)]) {
      seen[static_cast<std::size_t>(v)] = 1;
      loop.push_back(v);
      v = next[static_cast<std::size_t>(v)];
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

Eigen::Vector3d face_normal(const Mesh& m, int f) {
  Eigen::Vector3d a = m.vertex(m.F(f, 0)), b = m.vertex(m.F(f, 1)), c = m.vertex(m.F(f, 2));
  Eigen::Vector3d n = (b - a).cross(c - a);
  double l = n.norm();
  return l > 0 ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d face_gradient(const Mesh& m, const Eigen::VectorXd& D, int f) {
  int i = m.F(f, 0), j = m.F(f, 1), k = m.F(f, 2);
  Eigen::Vector3d a = m.vertex(i), b = m.vertex(j), c = m.vertex(k);
  Eigen::Vector3d n = (b - a).cross(c - a);
  double area2 = n.squaredNorm();
  if (area2 <= 0) return Eigen::Vector3d::Zero();
  // grad = sum_i D_i (n x e_i) / |n|^2 with e_i the edge opposite corner i.
  return (D[i] * n.cross(c - b) + D[j] * n.cross(a - c) + D[k] * n.cross(b - a)) / area2;
}

double mean_edge_length(const Mesh& m) {
  const int nf = m.faces();
  auto length = [&](int f, int i) { return (m.vertex(m.F(f, i)) - m.vertex(m.F(f, (i + 1) % 3))).norm(); };
  // One sum in face order (its order fixes its bits). On a large mesh the second half's lengths
  // are listed on the other core while this one sums the first half, then added in their order:
  // the same additions in the same order as the one loop, with half of the square roots and
  // gathers (most of its time) beside it. (The sum is a local of each loop: one held by reference
  // is stored and reloaded at every addition.)
  auto sum = [&](int f0, int f1, double s) {
    for (int f = f0; f < f1; ++f)
      for (int i = 0; i < 3; ++i) s += length(f, i);
    return s;
  };
  double s = 0;
  if (nf < 20000) {
    s = sum(0, nf, 0.0);
  } else {
    const int mid = nf / 2;
    // Every length is written before it is read: not zeroed first.
    const std::size_t n_rest = 3 * static_cast<std::size_t>(nf - mid);
    const std::unique_ptr<double[]> rest(new double[n_rest]);
    tbb::parallel_invoke([&] { s = sum(0, mid, 0.0); },
                         [&] {
                           double* out = rest.get();
                           for (int f = mid; f < nf; ++f)
                             for (int i = 0; i < 3; ++i) *out++ = length(f, i);
                         });
    double t = s;
    for (std::size_t k = 0; k < n_rest; ++k) t += rest[k];
    s = t;
  }
  return nf ? s / (3.0 * nf) : 0.0;
}

int nearest_vertex(const Mesh& m, const Eigen::Vector3d& p) {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m.vertices(); ++i) {
    double d = (m.vertex(i) - p).squaredNorm();
    if (d < bd) bd = d, best = i;
  }
  return best;
}

Mesh remove_unreferenced(const Mesh& m) {
  std::vector<int> map(static_cast<std::size_t>(m.vertices()), -1);
  int n = 0;
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i)
      if (map[static_cast<std::size_t>(m.F(f, i))] < 0) map[static_cast<std::size_t>(m.F(f, i))] = n++;
  Mesh out;
  out.V.resize(n, 3);
  for (int v = 0; v < m.vertices(); ++v)
    if (map[static_cast<std::size_t>(v)] >= 0) out.V.row(map[static_cast<std::size_t>(v)]) = m.V.row(v);
  out.F.resize(m.faces(), 3);
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) out.F(f, i) = map[static_cast<std::size_t>(m.F(f, i))];
  return out;
}

}  // namespace weave::geom::detail

#include <queue>

namespace weave::geom::detail {

std::vector<int> shortest_edge_path(const Mesh& m, const Topology& t, int from,
                                    const std::vector<char>& is_target, const std::vector<char>& allowed) {
  const auto nv = static_cast<std::size_t>(m.vertices());
  std::vector<double> dist(nv, std::numeric_limits<double>::infinity());
  std::vector<int> pred(nv, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[static_cast<std::size_t>(from)] = 0;
  q.emplace(0.0, from);
  int hit = -1;
  while (!q.empty()) {
    auto [d, v] = q.top();
    q.pop();
    if (d > dist[static_cast<std::size_t>(v)]) continue;
    if (v != from && is_target[static_cast<std::size_t>(v)]) {
      hit = v;
      break;
    }
    t.for_each_neighbour(v, [&, v = v, d = d](int u) {
      if (!allowed[static_cast<std::size_t>(u)]) return;
      double nd = d + (m.vertex(u) - m.vertex(v)).norm();
      if (nd < dist[static_cast<std::size_t>(u)]) {
        dist[static_cast<std::size_t>(u)] = nd;
        pred[static_cast<std::size_t>(u)] = v;
        q.emplace(nd, u);
      }
    });
  }
  std::vector<int> path;
  for (int v = hit; v >= 0; v = pred[static_cast<std::size_t>(v)]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace weave::geom::detail

namespace weave::geom {

void release_caches() { detail::forget_shared_topologies(); }

}  // namespace weave::geom
