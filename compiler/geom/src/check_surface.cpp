// Surface checks: degeneracy, duplicates, manifoldness, orientation, components, disk topology.
#include "weave/geom/check_surface.hpp"

#include <algorithm>
#include <numeric>

#include <Eigen/Geometry>
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include "topology.hpp"

namespace weave::geom {
namespace {

using diag::Diagnostic;
using diag::Severity;

struct Problems {
  const diag::Location& where;
  const MeshFile* file;
  diag::Diagnostics diags;

  void add(const std::string& msg, int first_face, const std::string& what) {
    diags.add(Diagnostic::at(Severity::error, where, msg));
    if (file && first_face >= 0 && static_cast<std::size_t>(first_face) < file->face_line.size() &&
        file->face_line[static_cast<std::size_t>(first_face)] > 0)
      diags.add(Diagnostic::at(Severity::note, diag::Location{file->path, file->face_line[static_cast<std::size_t>(first_face)], 0},
                               fmt::format("first {} is here", what)));
  }
  void raise_if_any() {
    if (!diags.empty()) throw diag::UserError(diags);
  }
};

std::string mesh_name(const MeshFile* file) { return file ? fmt::format("mesh `{}`", file->path) : std::string("surface"); }

int find_root(std::vector<int>& p, int x) {
  while (p[static_cast<std::size_t>(x)] != x) x = p[static_cast<std::size_t>(x)] = p[static_cast<std::size_t>(p[static_cast<std::size_t>(x)])];
  return x;
}

// How many of 0 .. n-1 are bad(i) and the least of them (-1: none), on both cores: a sum and a
// minimum, the same whatever the split.
template <class Bad>
std::pair<int, int> count_first(int n, const Bad& bad) {
  using Found = std::pair<int, int>;
  auto least = [](int a, int b) { return a < 0 ? b : b < 0 ? a : std::min(a, b); };
  return tbb::parallel_reduce(
      tbb::blocked_range<int>(0, n, 16384), Found{0, -1},
      [&](const tbb::blocked_range<int>& r, Found acc) {
        for (int i = r.begin(); i < r.end(); ++i)
          if (bad(i)) acc = {acc.first + 1, least(acc.second, i)};
        return acc;
      },
      [&](const Found& a, const Found& b) { return Found{a.first + b.first, least(a.second, b.second)}; });
}

}  // namespace

SurfaceStats check_surface(const Mesh& m, const diag::Location& where, const MeshFile* file, bool require_disk,
                           Scans scans) {
  Problems pr{where, file, {}};
  const std::string name = mesh_name(file);
  const int nf = m.faces();
  if (nf == 0) {
    pr.add(fmt::format("{} has no faces", name), -1, "");
    pr.raise_if_any();
  }

  // Degenerate and duplicate faces. A duplicate (the same three vertices as an earlier face that
  // has area) shares the edge opposite its first corner with that face: the topology's faces on
  // that edge find it, without sorting the faces.
  std::vector<char> deg(static_cast<std::size_t>(nf), 0);
  const auto [degenerate, first_deg] = scans == Scans::after_repair ? std::pair<int, int>{0, -1} : count_first(nf, [&](int f) {
    int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    bool flat = a == b || b == c || a == c;
    if (!flat) {
      Eigen::Vector3d pa = m.vertex(a), pb = m.vertex(b), pc = m.vertex(c);
      double lmax = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
      flat = (pb - pa).cross(pc - pa).norm() <= 1e-10 * lmax;
    }
    return deg[static_cast<std::size_t>(f)] = flat;
  });
  const auto shared = detail::shared_topology(m);
  const detail::Topology& topo = *shared;
  const bool all = scans != Scans::by_construction;
  const auto [duplicate, first_dup] = !all ? std::pair<int, int>{0, -1} : count_first(nf, [&](int f) {
    if (deg[static_cast<std::size_t>(f)]) return false;
    const int a = m.F(f, 0);
    for (int g : topo.edge_faces[static_cast<std::size_t>(topo.face_edges(f, 0))])
      if (g < f && !deg[static_cast<std::size_t>(g)] && (m.F(g, 0) == a || m.F(g, 1) == a || m.F(g, 2) == a)) return true;
    return false;
  });
  if (degenerate)
    pr.add(fmt::format("{} has {} degenerate face{} (repeated vertex or zero area) among {} faces; "
                       "remove them or collapse their short edges before weaving", name, degenerate,
                       degenerate == 1 ? "" : "s", nf), first_deg, "degenerate face");
  if (duplicate)
    pr.add(fmt::format("{} has {} duplicate face{} (same three vertices as another face); delete the copies",
                       name, duplicate, duplicate == 1 ? "" : "s"), first_dup, "duplicate face");
  pr.raise_if_any();

  SurfaceStats st;
  st.faces = nf;
  st.edges = static_cast<int>(topo.edges.size());
  st.vertices = count_first(m.vertices(), [&](int v) { return !topo.vertex_faces[static_cast<std::size_t>(v)].empty(); }).first;
  if (!all) {
    // Manifold, oriented, one piece and a disk by how the faces were indexed (Scans::by_construction).
    st.components = st.boundary_loops = 1;
    st.euler = st.vertices - st.edges + st.faces;
    WEAVE_ASSERT(st.euler == 1, fmt::format("a mesh built as a disk has V - E + F = {}", st.euler));
    return st;
  }

  // Manifold edges and vertices.
  const auto [bad_edges, first_bad] = count_first(static_cast<int>(topo.edges.size()), [&](int e) {
    return topo.edge_faces[static_cast<std::size_t>(e)].size() > 2;
  });
  if (bad_edges) {
    const auto first_bad_edge = static_cast<std::size_t>(first_bad);
    const auto ef = topo.edge_faces[first_bad_edge];
    const int first_bad_edge_face = *std::max_element(ef.begin(), ef.end());  // the last in file order: usually the stray one
    // Vertex numbers as the file counts them (OBJ from 1, OFF from 0).
    const int base = file && file->path.size() >= 4 && file->path.substr(file->path.size() - 4) == ".off" ? 0 : 1;
    const int va = topo.edges[first_bad_edge][0], vb = topo.edges[first_bad_edge][1];
    const Eigen::Vector3d pa = m.vertex(va), pb = m.vertex(vb);
    pr.add(fmt::format("{} is not manifold: {} edge{} shared by more than two faces (the first joins vertices {} and {}, "
                       "at [{:.1f}, {:.1f}, {:.1f}] and [{:.1f}, {:.1f}, {:.1f}] mm); a woven surface is one sheet: delete "
                       "the extra faces (a fin or a wall) or split the surface there",
                       name, bad_edges, bad_edges == 1 ? " is" : "s are", va + base, vb + base, pa.x(), pa.y(), pa.z(),
                       pb.x(), pb.y(), pb.z()),
           first_bad_edge_face, "face on a non-manifold edge");
  }
  pr.raise_if_any();
  // Each vertex's fan walked from its first face both ways through the edges at it: one fan visits all.
  auto bow_tie = [&](int v) {
    const auto fs = topo.vertex_faces[static_cast<std::size_t>(v)];
    if (fs.size() < 2) return false;
    auto edges_at = [&](int f, int out[2]) {
      int n = 0;
      for (int i = 0; i < 3; ++i)
        if (m.F(f, i) != v) out[n++] = topo.face_edges(f, i);
    };
    std::size_t seen = 1;
    int e0[2];
    edges_at(fs[0], e0);
    bool closed = false;
    for (int dir = 0; dir < 2 && !closed; ++dir) {
      int f = fs[0], e = e0[dir];
      for (std::size_t guard = 0; guard <= fs.size(); ++guard) {
        int g = topo.opposite_face(e, f);
        if (g < 0) break;
        if (g == fs[0]) {
          closed = true;
          break;
        }
        ++seen;
        int eg[2];
        edges_at(g, eg);
        e = eg[0] == e ? eg[1] : eg[0];
        f = g;
      }
    }
    return seen < fs.size();
  };
  const auto [bad_vertices, first_bad_vertex] = count_first(m.vertices(), bow_tie);
  const int first_bad_vertex_face = bad_vertices ? topo.vertex_faces[static_cast<std::size_t>(first_bad_vertex)][0] : -1;
  if (bad_vertices)
    pr.add(fmt::format("{} is not manifold: {} vertex{} where separate sheets touch (bow-tie); "
                       "duplicate the vertex for each sheet or remove a sheet", name, bad_vertices,
                       bad_vertices == 1 ? " is a point" : "es are points"),
           first_bad_vertex_face, "face at a non-manifold vertex");
  pr.raise_if_any();

  // Orientation: the two faces of an interior edge must use it in opposite directions.
  auto same_direction = [&](int e) {
    const auto ef = topo.edge_faces[static_cast<std::size_t>(e)];
    if (ef.size() != 2) return false;
    const auto& ed = topo.edges[static_cast<std::size_t>(e)];
    auto dir = [&](int f) {
      for (int i = 0; i < 3; ++i)
        if (m.F(f, i) == ed[0] && m.F(f, (i + 1) % 3) == ed[1]) return 1;
      return -1;
    };
    return dir(ef[0]) == dir(ef[1]);
  };
  const auto [flipped, first_flipped_edge] = count_first(static_cast<int>(topo.edges.size()), same_direction);
  const int first_flip = flipped ? topo.edge_faces[static_cast<std::size_t>(first_flipped_edge)][1] : -1;
  if (flipped)
    pr.add(fmt::format("{} is not consistently oriented: {} edge{} between faces with opposite normals; "
                       "re-orient the faces coherently (every face counter-clockwise seen from the same side)",
                       name, flipped, flipped == 1 ? " lies" : "s lie"), first_flip, "face with a flipped neighbour");
  pr.raise_if_any();

  // Components (faces joined through edges): a union-find, on a large mesh the faces in two halves
  // joined one core each through the edges inside their half, then the edges between the halves;
  // the count of roots and the pieces' sizes do not depend on the order of the unions.
  std::vector<int> parent(static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  const int ne = static_cast<int>(topo.edges.size());
  auto join = [&](int e) {
    const auto ef = topo.edge_faces[static_cast<std::size_t>(e)];
    parent[static_cast<std::size_t>(find_root(parent, ef[0]))] = find_root(parent, ef[1]);
  };
  if (nf >= 20000) {
    const int fmid = nf / 2;
    std::vector<int> across;  // interior edges between a face of each half
    auto within = [&](bool low) {
      for (int e = 0; e < ne; ++e) {
        const auto ef = topo.edge_faces[static_cast<std::size_t>(e)];
        if (ef.size() != 2) continue;
        const bool lo0 = ef[0] < fmid, lo1 = ef[1] < fmid;
        if (lo0 == lo1 && lo0 == low) join(e);
        else if (low && lo0 != lo1) across.push_back(e);
      }
    };
    tbb::parallel_invoke([&] { within(true); }, [&] { within(false); });
    for (int e : across) join(e);
  } else {
    for (int e = 0; e < ne; ++e)
      if (topo.edge_faces[static_cast<std::size_t>(e)].size() == 2) join(e);
  }
  st.components = count_first(nf, [&](int f) { return parent[static_cast<std::size_t>(f)] == f; }).first;
  if (st.components > 1) {
    std::vector<int> comp_size(static_cast<std::size_t>(nf), 0);  // per root
    for (int f = 0; f < nf; ++f) ++comp_size[static_cast<std::size_t>(find_root(parent, f))];
    std::vector<int> sizes;
    for (int s : comp_size)
      if (s) sizes.push_back(s);
    std::sort(sizes.rbegin(), sizes.rend());
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(sizes.size(), 5); ++i) list += (i ? ", " : "") + std::to_string(sizes[i]);
    if (sizes.size() > 5) list += ", ...";
    pr.add(fmt::format("{} has {} separate pieces (faces per piece: {}); a piece must be one connected surface: "
                       "delete the stray parts or weave each part as its own piece", name, st.components, list), -1, "");
  }
  pr.raise_if_any();

  // Disk topology.
  st.boundary_loops = static_cast<int>(detail::boundary_loops(m, topo).size());
  st.euler = st.vertices - st.edges + st.faces;
  st.genus = (2 - st.euler - st.boundary_loops) / 2;
  if (!require_disk) return st;
  if (st.boundary_loops == 0) {
    pr.add(fmt::format("{} is closed (no boundary; V - E + F = {}): the weaving needs a disk; cut the surface open "
                       "along a curve (e.g. delete a strip of faces) so that it has one boundary loop", name, st.euler), -1, "");
  } else if (st.boundary_loops > 1) {
    pr.add(fmt::format("{} is not a disk: it has {} boundary loops (V - E + F = {}{}); the weaving needs exactly one "
                       "boundary loop. Cut it open with a dart from each inner boundary to the outer one "
                       "(`dart from [x, y, z] to [x, y, z]`), or cut the mesh there",
                       name, st.boundary_loops, st.euler,
                       st.boundary_loops == 2 && st.genus == 0 ? ", an annulus" : ""), -1, "");
  } else if (st.euler != 1) {
    pr.add(fmt::format("{} is not a disk: V - E + F = {} with one boundary loop means {} handle{}; "
                       "cut each handle open or fill it", name, st.euler, st.genus, st.genus == 1 ? "" : "s"), -1, "");
  }
  pr.raise_if_any();
  return st;
}

}  // namespace weave::geom
