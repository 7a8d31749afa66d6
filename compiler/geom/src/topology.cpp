// Edge and boundary adjacency of an indexed triangle mesh.
#include "topology.hpp"

#include <algorithm>
#include <limits>

#include <Eigen/Geometry>

namespace weave::geom::detail {

Topology::Topology(const Mesh& m) {
  const int nv = m.vertices(), nf = m.faces();
  vertex_edges_.assign(static_cast<std::size_t>(nv), {});
  vertex_faces.assign(static_cast<std::size_t>(nv), {});
  face_edges.resize(nf, 3);
  for (int f = 0; f < nf; ++f) {
    for (int i = 0; i < 3; ++i) {
      int a = m.F(f, (i + 1) % 3), b = m.F(f, (i + 2) % 3);
      if (a > b) std::swap(a, b);
      int e = find_edge(a, b);
      if (e < 0) {
        e = static_cast<int>(edges.size());
        edges.push_back({a, b});
        edge_faces.emplace_back();
        vertex_edges_[static_cast<std::size_t>(a)].emplace_back(b, e);
        vertex_edges_[static_cast<std::size_t>(b)].emplace_back(a, e);
      }
      edge_faces[static_cast<std::size_t>(e)].push_back(f);
      face_edges(f, i) = e;
      vertex_faces[static_cast<std::size_t>(m.F(f, i))].push_back(f);
    }
  }
}

int Topology::find_edge(int a, int b) const {
  for (auto [o, e] : vertex_edges_[static_cast<std::size_t>(a)])
    if (o == b) return e;
  return -1;
}

int Topology::opposite_face(int e, int f) const {
  const auto& fs = edge_faces[static_cast<std::size_t>(e)];
  if (fs.size() != 2) return -1;
  return fs[0] == f ? fs[1] : fs[0];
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
  double s = 0;
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) s += (m.vertex(m.F(f, i)) - m.vertex(m.F(f, (i + 1) % 3))).norm();
  return m.faces() ? s / (3.0 * m.faces()) : 0.0;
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
  std::vector<std::vector<int>> nbr(nv);
  for (const auto& e : t.edges) {
    nbr[static_cast<std::size_t>(e[0])].push_back(e[1]);
    nbr[static_cast<std::size_t>(e[1])].push_back(e[0]);
  }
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
    for (int u : nbr[static_cast<std::size_t>(v)]) {
      if (!allowed[static_cast<std::size_t>(u)]) continue;
      double nd = d + (m.vertex(u) - m.vertex(v)).norm();
      if (nd < dist[static_cast<std::size_t>(u)]) {
        dist[static_cast<std::size_t>(u)] = nd;
        pred[static_cast<std::size_t>(u)] = v;
        q.emplace(nd, u);
      }
    }
  }
  std::vector<int> path;
  for (int v = hit; v >= 0; v = pred[static_cast<std::size_t>(v)]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace weave::geom::detail
