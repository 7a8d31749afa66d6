// Isotropic remeshing through CGAL's Polygon Mesh Processing, boundary protected.
#include "weave/geom/remesh_surface.hpp"

#include <algorithm>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

namespace weave::geom {
namespace {

using K = CGAL::Epick;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

}  // namespace

bool needs_remesh(const Mesh& m, double stitch_width_mm) {
  // The 95th percentile (element k of the sorted corner edge lengths) is above the limit exactly when
  // at most k lengths are at or below it: a count, without storing or selecting the lengths.
  const std::size_t n = static_cast<std::size_t>(m.faces()) * 3;
  if (n == 0) return false;
  const std::size_t k = n * 95 / 100;
  const double limit = 2.0 * stitch_width_mm;
  std::size_t at_most = 0;
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) at_most += (m.vertex(m.F(f, i)) - m.vertex(m.F(f, (i + 1) % 3))).norm() <= limit;
  return at_most <= k;
}

Mesh remesh_surface(const Mesh& m, double target_edge_mm, int iterations) {
  SM sm;
  std::vector<SM::Vertex_index> vi(static_cast<std::size_t>(m.vertices()));
  for (int v = 0; v < m.vertices(); ++v) vi[static_cast<std::size_t>(v)] = sm.add_vertex(K::Point_3(m.V(v, 0), m.V(v, 1), m.V(v, 2)));
  for (int f = 0; f < m.faces(); ++f)
    sm.add_face(vi[static_cast<std::size_t>(m.F(f, 0))], vi[static_cast<std::size_t>(m.F(f, 1))], vi[static_cast<std::size_t>(m.F(f, 2))]);

  std::vector<SM::Edge_index> border;
  PMP::border_halfedges(faces(sm), sm, boost::make_function_output_iterator([&](SM::Halfedge_index h) { border.push_back(edge(h, sm)); }));
  PMP::split_long_edges(border, target_edge_mm * 4.0 / 3.0 * 0.99, sm);
  auto constrained = sm.add_property_map<SM::Edge_index, bool>("e:constrained", false).first;
  for (auto e : edges(sm))
    if (is_border(e, sm)) constrained[e] = true;
  PMP::isotropic_remeshing(faces(sm), target_edge_mm, sm,
                           CGAL::parameters::number_of_iterations(iterations)
                               .edge_is_constrained_map(constrained)
                               .protect_constraints(true));
  sm.collect_garbage();

  Mesh out;
  out.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  std::vector<int> id(sm.num_vertices(), -1);
  int n = 0;
  for (auto v : vertices(sm)) {
    const auto& p = sm.point(v);
    out.V.row(n) << p.x(), p.y(), p.z();
    id[v.idx()] = n++;
  }
  out.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  int f = 0;
  for (auto fc : faces(sm)) {
    int c = 0;
    for (auto v : vertices_around_face(halfedge(fc, sm), sm)) out.F(f, c++) = id[v.idx()];
    ++f;
  }
  return out;
}

}  // namespace weave::geom
