// Interior extrema by 0-dimensional persistence over the vertex graph.
#include "weave/geom/interior_extrema.hpp"

#include <algorithm>

#include <tbb/parallel_invoke.h>

#include "topology.hpp"

namespace weave::geom {
namespace {

// Maxima of F (pass -D for minima).
void maxima(const Mesh& m, const detail::Topology& t, const std::vector<char>& on_boundary, const Eigen::VectorXd& F,
            double tol, bool is_max, const Eigen::VectorXd& D, std::vector<Extremum>& out) {
  const auto nv = static_cast<std::size_t>(m.vertices());
  // A region is born at a vertex no neighbour precedes in the sweep (decreasing F, ties by id).
  // When every such vertex is on the boundary, every region touches the boundary from its birth
  // and none can die as an interior extremum: the sweep (a sort and a union-find) is skipped.
  auto precedes = [&](int u, int v) { return F[u] > F[v] || (F[u] == F[v] && u < v); };
  // A vertex's scan stops at its first neighbour that precedes it (most have one among the first
  // few), the same answer as asking all of them.
  auto born_here = [&](int v) {
    for (int e : t.vertex_edges[static_cast<std::size_t>(v)]) {
      const auto& ends = t.edges[static_cast<std::size_t>(e)];
      if (precedes(ends[0] == v ? ends[1] : ends[0], v)) return false;
    }
    return true;
  };
  bool interior_birth = false;
  for (std::size_t v = 0; v < nv && !interior_birth; ++v) interior_birth = !on_boundary[v] && born_here(static_cast<int>(v));
  if (!interior_birth) return;
  // Decreasing F, ties by vertex id: sorted as (-F, id) pairs, which keeps the keys next to each
  // other in memory instead of gathering them through F at every comparison (the same order).
  std::vector<std::pair<double, int>> keyed(nv);
  for (std::size_t v = 0; v < nv; ++v) keyed[v] = {-F[static_cast<Eigen::Index>(v)], static_cast<int>(v)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> order(nv);
  for (std::size_t i = 0; i < nv; ++i) order[i] = keyed[i].second;
  std::vector<int> parent(nv, -1), birth_vertex(nv, -1);
  std::vector<char> boundary(nv, 0);
  auto root = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  auto die = [&](int r, double level) {
    int v = birth_vertex[static_cast<std::size_t>(r)];
    double pers = F[v] - level;
    if (pers > tol) out.push_back(Extremum{v, m.vertex(v), D[v], pers, is_max});
  };
  for (int v : order) {
    const auto sv = static_cast<std::size_t>(v);
    parent[sv] = v;
    birth_vertex[sv] = v;
    boundary[sv] = on_boundary[sv];
    t.for_each_neighbour(v, [&](int u) {
      if (parent[static_cast<std::size_t>(u)] < 0) return;
      int a = root(v), b = root(u);
      if (a == b) return;
      const auto sa = static_cast<std::size_t>(a), sb = static_cast<std::size_t>(b);
      if (boundary[sa] && boundary[sb]) {
        parent[sa] = b;
      } else if (boundary[sa] || boundary[sb]) {
        int interior = boundary[sa] ? b : a, other = boundary[sa] ? a : b;
        die(interior, F[v]);
        parent[static_cast<std::size_t>(interior)] = other;
      } else {  // the younger (lower birth) region dies
        int ba = birth_vertex[sa], bb = birth_vertex[sb];
        bool a_older = F[ba] > F[bb] || (F[ba] == F[bb] && ba < bb);
        int young = a_older ? b : a, old = a_older ? a : b;
        die(young, F[v]);
        parent[static_cast<std::size_t>(young)] = old;
      }
    });
  }
}

}  // namespace

std::vector<Extremum> interior_extrema(const Mesh& m, const Eigen::VectorXd& D, double tolerance_mm) {
  const auto shared = detail::shared_topology(m);
  return interior_extrema(m, *shared, D, tolerance_mm);
}

std::vector<Extremum> interior_extrema(const Mesh& m, const detail::Topology& t, const Eigen::VectorXd& D, double tolerance_mm) {
  auto on_boundary = detail::boundary_vertices(m, t);
  // Maxima and minima are independent sweeps: one core each.
  std::vector<Extremum> out, low;
  const Eigen::VectorXd minus = -D;
  tbb::parallel_invoke([&] { maxima(m, t, on_boundary, D, tolerance_mm, true, D, out); },
                       [&] { maxima(m, t, on_boundary, minus, tolerance_mm, false, D, low); });
  out.insert(out.end(), low.begin(), low.end());
  std::sort(out.begin(), out.end(), [](const Extremum& a, const Extremum& b) { return a.prominence_mm > b.prominence_mm; });
  return out;
}

}  // namespace weave::geom
