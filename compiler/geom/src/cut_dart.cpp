// Dart cutting: split a mesh along an edge path by duplicating the vertices on one side.
#include "weave/geom/cut_dart.hpp"

#include <algorithm>
#include <numeric>

#include "topology.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::geom {

DartCut cut_dart(const Mesh& m, const std::vector<int>& path) {
  WEAVE_ASSERT(path.size() >= 2, "a dart needs at least one edge");
  const auto shared = detail::shared_topology(m);
  const detail::Topology& t = *shared;
  auto on_boundary = detail::boundary_vertices(m, t);
  WEAVE_ASSERT(on_boundary[static_cast<std::size_t>(path.back())], "a dart ends on the boundary");
  DartCut out;
  out.mesh = m;
  out.path = path;
  out.original.resize(static_cast<std::size_t>(m.vertices()));
  std::iota(out.original.begin(), out.original.end(), 0);
  std::vector<Eigen::Vector3d> extra;

  // Corner of vertex v in face f, and the faces' (v, a, b) counter-clockwise successors.
  auto corner = [&](int f, int v) {
    for (int i = 0; i < 3; ++i)
      if (m.F(f, i) == v) return i;
    return -1;
  };
  auto face_after = [&](int v, int a) {  // face (v, a, b)
    for (int f : t.vertex_faces[static_cast<std::size_t>(v)])
      if (m.F(f, (corner(f, v) + 1) % 3) == a) return f;
    return -1;
  };
  auto face_before = [&](int v, int b) {  // face (v, a, b)
    for (int f : t.vertex_faces[static_cast<std::size_t>(v)])
      if (m.F(f, (corner(f, v) + 2) % 3) == b) return f;
    return -1;
  };
  std::vector<std::pair<int, int>> reassign;  // (face, vertex) -> the new copy of vertex
  std::vector<int> copy_of;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const int v = path[i];
    std::vector<int> side;
    if (i == 0) {
      if (!on_boundary[static_cast<std::size_t>(v)]) continue;  // interior tip stays whole
      // Right of p0 -> p1: rotate clockwise from edge (v, p1) until the boundary.
      int b = path[1];
      for (int f = face_before(v, b), guard = 0; f >= 0 && guard < 1000; ++guard) {
        side.push_back(f);
        b = m.F(f, (corner(f, v) + 1) % 3);
        f = face_before(v, b);
      }
    } else {
      const int prev = path[i - 1];
      const int next = i + 1 < path.size() ? path[i + 1] : -1;
      WEAVE_ASSERT(next < 0 || !on_boundary[static_cast<std::size_t>(v)], "inner dart vertices are interior");
      // Right of the path: rotate counter-clockwise from edge (v, prev) to edge (v, next) or the boundary.
      int a = prev;
      for (int guard = 0; guard < 1000; ++guard) {
        if (a == next) break;
        int f = face_after(v, a);
        if (f < 0) break;
        side.push_back(f);
        a = m.F(f, (corner(f, v) + 2) % 3);
      }
    }
    WEAVE_ASSERT(!side.empty(), "a dart vertex has faces on the right of the path");
    const int nv = m.vertices() + static_cast<int>(extra.size());
    extra.push_back(m.vertex(v));
    out.original.push_back(v);
    for (int f : side) reassign.emplace_back(f, v), copy_of.push_back(nv);
  }
  out.mesh.V.conservativeResize(m.vertices() + static_cast<int>(extra.size()), 3);
  for (std::size_t i = 0; i < extra.size(); ++i) out.mesh.V.row(m.vertices() + static_cast<int>(i)) = extra[i].transpose();
  for (std::size_t r = 0; r < reassign.size(); ++r) {
    auto [f, v] = reassign[r];
    out.mesh.F(f, corner(f, v)) = copy_of[r];
  }
  return out;
}

DartRecord dart_record(const Mesh& m, const std::vector<int>& path, bool automatic) {
  WEAVE_ASSERT(!path.empty(), "a dart has a path");
  double len = 0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (m.vertex(path[i]) - m.vertex(path[i - 1])).norm();
  return {m.vertex(path.front()), m.vertex(path.back()), len, automatic};
}

std::vector<int> apply_dart(Mesh& m, std::vector<int>* side, const std::vector<int>& path) {
  DartCut cut = cut_dart(m, path);
  if (side)
    for (std::size_t v = side->size(); v < cut.original.size(); ++v)
      side->push_back((*side)[static_cast<std::size_t>(cut.original[v])]);
  m = std::move(cut.mesh);
  return std::move(cut.original);
}

}  // namespace weave::geom
