// Tests of the staged signed field (GeodesicField) and of the subdivision's derived topology.
#include <cmath>

#include <catch2/catch.hpp>

#include "../../../compiler/geom/src/topology.hpp"  // internal: the derived topology is checked against the built one
#include "data_path.hpp"
#include "weave/geom/cut_source.hpp"
#include "weave/geom/exact_geodesic_distance.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/interior_extrema.hpp"
#include "weave/geom/parametric_surface.hpp"
#include "weave/geom/read_mesh_file.hpp"

using namespace weave::geom;

namespace {

Mesh surface(SurfaceKind kind, std::map<std::string, double> params, double h) {
  SurfaceSpec s;
  s.kind = kind;
  s.params = std::move(params);
  return parametric_surface(s, h);
}

SourceSpec plane_x0() {
  SourceSpec s;
  s.kind = SourceKind::plane;
  s.normal = {1, 0, 0};
  s.point = {0, 0, 0};
  return s;
}

// The midpoint subdivision as geodesic_distance numbers it: the midpoint of edge e is vertex
// #V + e; face f becomes 4f (corner a), 4f + 1 (b), 4f + 2 (c), 4f + 3 (centre).
Mesh midpoint_subdivision(const Mesh& m, const detail::Topology& t) {
  const int nv = m.vertices(), ne = static_cast<int>(t.edges.size());
  Mesh s;
  s.V.resize(nv + ne, 3);
  s.V.topRows(nv) = m.V;
  for (int e = 0; e < ne; ++e)
    s.V.row(nv + e) = 0.5 * (m.V.row(t.edges[static_cast<std::size_t>(e)][0]) + m.V.row(t.edges[static_cast<std::size_t>(e)][1]));
  s.F.resize(4 * m.faces(), 3);
  for (int f = 0; f < m.faces(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ea = nv + t.face_edges(f, 0), eb = nv + t.face_edges(f, 1), ec = nv + t.face_edges(f, 2);
    s.F.row(4 * f + 0) << a, ec, eb;
    s.F.row(4 * f + 1) << ec, b, ea;
    s.F.row(4 * f + 2) << eb, ea, c;
    s.F.row(4 * f + 3) << ea, eb, ec;
  }
  return s;
}

void same_topology(const detail::Topology& a, const detail::Topology& b) {
  CHECK(a.edges == b.edges);
  CHECK(a.edge_faces.start == b.edge_faces.start);
  CHECK(a.edge_faces.items == b.edge_faces.items);
  CHECK(a.face_edges == b.face_edges);
  CHECK(a.vertex_faces.start == b.vertex_faces.start);
  CHECK(a.vertex_faces.items == b.vertex_faces.items);
  CHECK(a.vertex_edges.start == b.vertex_edges.start);
  CHECK(a.vertex_edges.items == b.vertex_edges.items);
}

// Mean and max relative error of |D| against E over vertices at least `skip` mm from the source.
std::pair<double, double> rel_error(const Eigen::VectorXd& D, const Eigen::VectorXd& E, double skip) {
  double sum = 0, mx = 0;
  int n = 0;
  for (Eigen::Index v = 0; v < D.size(); ++v) {
    if (E[v] < skip) continue;
    const double e = std::abs(std::abs(D[v]) - E[v]) / E[v];
    sum += e, mx = std::max(mx, e), ++n;
  }
  return {sum / n, mx};
}

std::vector<int> vertices_of(const std::vector<Extremum>& ext) {
  std::vector<int> v;
  for (const auto& e : ext) v.push_back(e.vertex);
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("topology: the subdivision's topology derived from the coarse one is the built one", "[geom][topology]") {
  std::vector<Mesh> meshes;
  meshes.push_back(surface(SurfaceKind::hemisphere, {{"radius", 12}}, 2.0));
  meshes.push_back(surface(SurfaceKind::triple_peak, {{"width", 40}, {"height", 30}, {"peak", 10}}, 2.0));
  meshes.push_back(cut_source(surface(SurfaceKind::plate, {{"width", 13}, {"height", 7}}, 1.5), plane_x0()).mesh);
  meshes.push_back(read_mesh_file(weave::test::source_path("examples/meshes/triple_peak.obj"), 6.5, {}).mesh);
  for (const Mesh& m : meshes) {
    const detail::Topology t(m);
    const Mesh fine = midpoint_subdivision(m, t);
    INFO(m.faces() << " coarse faces");
    same_topology(detail::Topology::of_subdivision(m, t, fine), detail::Topology(fine));
    // Twice, as the h/4 level is made from the h/2 one.
    const detail::Topology tf = detail::Topology::of_subdivision(m, t, fine);
    const Mesh finer = midpoint_subdivision(fine, tf);
    same_topology(detail::Topology::of_subdivision(fine, tf, finer), detail::Topology(finer));
  }
}

TEST_CASE("GeodesicField: the signed field, its sides marched apart, matches CGAL's exact geodesics", "[geom][field][oracle]") {
  struct Case {
    const char* name;
    Mesh mesh;
  };
  std::vector<Case> cases;
  cases.push_back({"hemisphere", surface(SurfaceKind::hemisphere, {{"radius", 25}}, 2.0)});
  cases.push_back({"saddle", surface(SurfaceKind::saddle, {{"width", 50}, {"height", 40}, {"depth", 8}}, 2.0)});
  cases.push_back({"triple peak", surface(SurfaceKind::triple_peak, {{"width", 60}, {"height", 40}, {"peak", 12}}, 2.0)});
  for (auto& c : cases) {
    SourceCut cut = cut_source(c.mesh, plane_x0());
    REQUIRE(cut.is_signed);
    INFO(c.name << ": " << cut.mesh.faces() << " faces");
    GeodesicField field(cut.mesh, cut.source, cut.side);
    field.finish();
    const Eigen::VectorXd& D = field.values();
    for (int v = 0; v < cut.mesh.vertices(); ++v) {
      const int s = cut.side[static_cast<std::size_t>(v)];
      CHECK((s > 0 ? D[v] > 0 : s < 0 ? D[v] < 0 : D[v] == 0));
    }
    CHECK(D == signed_geodesic_distance(cut.mesh, cut.source, cut.side));
    const Eigen::VectorXd E = exact_geodesic_distance(cut.mesh, cut.source);
    auto [mean, mx] = rel_error(D, E, 2.0);
    INFO("mean relative error " << mean << ", max " << mx);
    CHECK(mean < 0.005);
    CHECK(mx < 0.05);
    // Not worse than the one-march unsigned field by more than round-off.
    auto [mean1, mx1] = rel_error(geodesic_distance(cut.mesh, cut.source), E, 2.0);
    CHECK(mean <= mean1 * 1.01 + 1e-9);
  }
}

TEST_CASE("GeodesicField: the triple peak's extrema are the same vertices on the h/2 estimate and the final field", "[geom][field][darts]") {
  // darts = auto finds the darts' start vertices on the h/2 estimate when h/4 is pending.
  for (double scale : {6.5, 13.0}) {
    const Mesh m = read_mesh_file(weave::test::source_path("examples/meshes/triple_peak.obj"), scale, {}).mesh;
    SourceCut cut = cut_source(m, plane_x0());
    GeodesicField field(cut.mesh, cut.source, cut.side);
    INFO("scale " << scale);
    REQUIRE(field.refined());
    REQUIRE(!field.complete());
    const double tol = 0.02 * 2.0;
    const auto early = interior_extrema(cut.mesh, field.values(), tol);
    field.finish();
    REQUIRE(field.complete());
    const auto final = interior_extrema(cut.mesh, field.values(), tol);
    CHECK(early.size() == 2);
    CHECK(vertices_of(early) == vertices_of(final));
    CHECK(field.values() == signed_geodesic_distance(cut.mesh, cut.source, cut.side));
  }
}
