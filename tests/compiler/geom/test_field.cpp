// Tests of the source embedding and the geodesic field against closed forms and CGAL's exact geodesics, the staged
// signed field (GeodesicField) and the subdivision's derived topology.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <tuple>

#include <Eigen/Geometry>

#include <catch2/catch.hpp>

#include "../../../compiler/geom/src/topology.hpp"  // internal: the derived topology is checked against the built one
#include "data_path.hpp"
#include "weave/geom/caches.hpp"
#include "weave/geom/check_surface.hpp"
#include "weave/geom/cut_dart.hpp"
#include "weave/geom/cut_source.hpp"
#include "weave/geom/exact_geodesic_distance.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/interior_extrema.hpp"
#include "weave/geom/isocurves.hpp"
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

// Mean and max relative error of D against E over vertices at least `skip` mm from the source.
std::pair<double, double> rel_error(const Eigen::VectorXd& D, const Eigen::VectorXd& E, double skip) {
  double sum = 0, mx = 0;
  int n = 0;
  for (Eigen::Index v = 0; v < D.size(); ++v) {
    if (E[v] < skip) continue;
    double e = std::abs(D[v] - E[v]) / E[v];
    sum += e, mx = std::max(mx, e), ++n;
  }
  return {sum / n, mx};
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

std::vector<int> vertices_of(const std::vector<Extremum>& ext) {
  std::vector<int> v;
  for (const auto& e : ext) v.push_back(e.vertex);
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("cut_source: the plane x = 0 becomes mesh edges exactly, with signed sides", "[geom][source]") {
  // Rotate the ring mesh so that no vertex lies on x = 0 (as on the vest meshes).
  Mesh m = surface(SurfaceKind::hemisphere, {{"radius", 20}}, 2.0);
  Eigen::Matrix3d rot = Eigen::AngleAxisd(0.1234, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.V = m.V * rot.transpose();
  SourceCut cut = cut_source(m, plane_x0());
  CHECK(cut.is_signed);
  CHECK(cut.mesh.faces() > m.faces());
  CHECK(check_surface(cut.mesh, {}).euler == 1);
  REQUIRE(cut.source.size() > 20);
  for (int v : cut.source) CHECK(std::abs(cut.mesh.V(v, 0)) < 1e-9);
  for (int v = 0; v < cut.mesh.vertices(); ++v)
    if (cut.side[static_cast<std::size_t>(v)] != 0) CHECK((cut.mesh.V(v, 0) > 0) == (cut.side[static_cast<std::size_t>(v)] > 0));
}

TEST_CASE("cut_source: a large mesh's plane cut, made over chunks, keeps edge and face order", "[geom][source]") {
  // Over 130k edges: the cut runs in several chunks of edges and faces, joined in order.
  Mesh m = surface(SurfaceKind::plate, {{"width", 300}, {"height", 260}}, 1.0);
  const int nv = m.vertices();
  const detail::Topology t(m);
  REQUIRE(t.edges.size() > 3 * 65536);
  SourceSpec s = plane_x0();
  s.normal = {1, 0.3, 0};
  s.point = {0.37, 0, 0};
  SourceCut cut = cut_source(m, s);
  REQUIRE(cut.is_signed);
  const Mesh& c = cut.mesh;
  REQUIRE(c.vertices() > nv + 200);
  const detail::Topology tc(c);
  // Each new vertex lies on an edge of m, and the new vertices come in the order of those edges.
  int last_edge = -1;
  bool ordered = true;
  for (int w = nv; w < c.vertices(); ++w) {
    int on = -1;
    for (int e : tc.vertex_edges[static_cast<std::size_t>(w)])
      for (int e2 : tc.vertex_edges[static_cast<std::size_t>(w)]) {
        const int a = tc.edges[static_cast<std::size_t>(e)][0] == w ? tc.edges[static_cast<std::size_t>(e)][1] : tc.edges[static_cast<std::size_t>(e)][0];
        const int b = tc.edges[static_cast<std::size_t>(e2)][0] == w ? tc.edges[static_cast<std::size_t>(e2)][1] : tc.edges[static_cast<std::size_t>(e2)][0];
        if (a >= nv || b >= nv || a >= b) continue;
        const int eab = t.find_edge(a, b);
        const Eigen::Vector3d pa = c.vertex(a), pb = c.vertex(b), pw = c.vertex(w);
        if (eab >= 0 && ((pw - pa).cross(pb - pa)).norm() < 1e-9 * (pb - pa).squaredNorm()) on = eab;
      }
    REQUIRE(on >= 0);
    ordered = ordered && on > last_edge;
    last_edge = on;
  }
  CHECK(ordered);
  // The faces the plane does not split keep their order (and no face has vertices on both sides).
  std::map<std::array<int, 3>, int> index;
  for (int f = 0; f < m.faces(); ++f) index[{m.F(f, 0), m.F(f, 1), m.F(f, 2)}] = f;
  int last_face = -1, kept = 0;
  bool faces_ordered = true, one_side = true;
  for (int f = 0; f < c.faces(); ++f) {
    int pos = 0, neg = 0;
    for (int i = 0; i < 3; ++i) pos |= cut.side[static_cast<std::size_t>(c.F(f, i))] > 0, neg |= cut.side[static_cast<std::size_t>(c.F(f, i))] < 0;
    one_side = one_side && !(pos && neg);
    if (c.F(f, 0) >= nv || c.F(f, 1) >= nv || c.F(f, 2) >= nv) continue;
    auto it = index.find({c.F(f, 0), c.F(f, 1), c.F(f, 2)});
    REQUIRE(it != index.end());
    faces_ordered = faces_ordered && it->second > last_face;
    last_face = it->second;
    ++kept;
  }
  CHECK(faces_ordered);
  CHECK(one_side);
  CHECK(kept < m.faces());
  // The same surface: the area is kept.
  auto area = [](const Mesh& x) {
    double a = 0;
    for (int f = 0; f < x.faces(); ++f)
      a += 0.5 * (x.vertex(x.F(f, 1)) - x.vertex(x.F(f, 0))).cross(x.vertex(x.F(f, 2)) - x.vertex(x.F(f, 0))).norm();
    return a;
  };
  CHECK(area(c) == Approx(area(m)).epsilon(1e-9));
}

TEST_CASE("isocurves: a large plate's levels, listed over chunks of faces, are whole", "[geom][isocurves]") {
  // Over 65k faces: the faces are listed by level over several chunks; a lost or misplaced chunk
  // would break a level into pieces or shorten it.
  Mesh m = surface(SurfaceKind::plate, {{"width", 300}, {"height", 260}}, 1.0);
  REQUIRE(m.faces() > 4 * 32768);
  const Eigen::VectorXd D = m.V.col(0);
  const auto curves = isocurves(m, D, 10.0, {}, nullptr, false);
  REQUIRE(curves.size() == 29);  // x = -140, ..., 140: the edges x = +-150 lie on the boundary
  CHECK(curves.front().distance_mm == -140);
  for (const auto& c : curves) {
    INFO("k = " << c.k);
    CHECK(c.piece_begin.size() == 1);
    CHECK(c.length_mm == Approx(260.0).epsilon(1e-9));
    double off = 0;
    for (const auto& p : c.points) off = std::max(off, std::abs(p.x() - c.distance_mm));
    CHECK(off < 1e-9);
  }
}

TEST_CASE("isocurves: a level that cuts a corner off the boundary keeps that piece", "[geom][isocurves]") {
  // A vest back's waist corner in small: a 40 mm plate whose right side is pulled to x = 10.6 mm at the
  // bottom corner, in to 9.4 mm above it and out to 12.5 mm at the top (an armhole's width beyond), and
  // D = x. Level 10 crosses the top part (a whole piece) and, at the corner, a sliver shorter than two
  // stitch widths. The sliver is woven: dropped, it left the corner 2.6 mm of field beyond level 8.
  Mesh m = surface(SurfaceKind::plate, {{"width", 40}, {"height", 40}}, 1.0);
  auto side = [](double y) {  // the right side's x at height y
    if (y <= -19) return 10.6 - (y + 20) * 1.0;
    if (y <= 0) return 9.6 - (y + 19) * (0.2 / 19);
    return std::min(12.5, 9.4 + y * (3.1 / 4));
  };
  for (int v = 0; v < m.vertices(); ++v) m.V(v, 0) = (m.V(v, 0) + 20) / 40 * (side(m.V(v, 1)) + 20) - 20;
  const Eigen::VectorXd D = m.V.col(0);
  std::vector<weave::diag::Diagnostic> notes;
  const auto curves = isocurves(m, D, 2.0, {"piece.weave", 3, 4}, &notes, false);
  const auto level = std::find_if(curves.begin(), curves.end(), [](const Isocurve& c) { return c.k == 5; });
  REQUIRE(level != curves.end());
  REQUIRE(level->piece_begin.size() == 2);  // the corner's piece first (the warp runs up), then the top's
  const Eigen::Vector3d corner = level->points[static_cast<std::size_t>(level->piece_begin[1]) - 1];
  CHECK(level->points.front().y() == Approx(-20));
  CHECK(corner.x() == Approx(10).margin(1e-9));
  CHECK(corner.y() < -19);
  CHECK(level->points[static_cast<std::size_t>(level->piece_begin[1])].y() > 0);
  REQUIRE(notes.size() == 1);
  CHECK_THAT(notes[0].message, Catch::Contains("warp isocurve k = 5: kept an open") && Catch::Contains("a corner of the boundary"));
}

TEST_CASE("isocurves: of several levels that fail, the error names the first", "[geom][isocurves]") {
  // Distance from the plate's centre: every level is a closed loop. The levels are traced on both
  // cores; the error is still the one a loop over the levels meets first.
  Mesh m = surface(SurfaceKind::plate, {{"width", 60}, {"height", 60}}, 1.0);
  Eigen::VectorXd D(m.vertices());
  for (int v = 0; v < m.vertices(); ++v) D[v] = m.vertex(v).norm();
  try {
    isocurves(m, D, 2.0, {"piece.weave", 3, 4}, nullptr, false);
    FAIL("no error");
  } catch (const weave::diag::UserError& e) {
    CHECK_THAT(e.diagnostics().str(), Catch::StartsWith("piece.weave:3:4: error: warp isocurve k = 1 (distance 2.00 mm) is a closed loop"));
  }
}

TEST_CASE("cut_source: a plane that misses the surface is refused at the source", "[geom][source]") {
  Mesh m = surface(SurfaceKind::plate, {{"width", 10}, {"height", 10}}, 2.0);
  SourceSpec s = plane_x0();
  s.point = {30, 0, 0};
  s.where = {"piece.weave", 7, 10};
  try {
    cut_source(m, s);
    FAIL("no error");
  } catch (const weave::diag::UserError& e) {
    CHECK_THAT(e.diagnostics().str(), Catch::StartsWith("piece.weave:7:10: error: source plane does not meet the surface"));
  }
}

TEST_CASE("cut_source: a polyline from -y to +y has +x on its positive side", "[geom][source]") {
  Mesh m = surface(SurfaceKind::plate, {{"width", 20}, {"height", 20}}, 1.0);
  SourceSpec s;
  s.kind = SourceKind::polyline;
  s.points = {{0, -10, 0}, {0, 10, 0}};
  SourceCut cut = cut_source(m, s);
  CHECK(cut.is_signed);
  for (int v = 0; v < cut.mesh.vertices(); ++v)
    if (std::abs(cut.mesh.V(v, 0)) > 1e-9) CHECK((cut.mesh.V(v, 0) > 0) == (cut.side[static_cast<std::size_t>(v)] > 0));
}

TEST_CASE("geodesic_distance: a plate's distance from x = 0 is |x|", "[geom][field]") {
  Mesh m = surface(SurfaceKind::plate, {{"width", 31}, {"height", 17}}, 1.0);
  SourceCut cut = cut_source(m, plane_x0());
  Eigen::VectorXd D = geodesic_distance(cut.mesh, cut.source);
  CHECK(D.allFinite());
  for (int v = 0; v < cut.mesh.vertices(); ++v) CHECK(D[v] == Approx(std::abs(cut.mesh.V(v, 0))).margin(1e-9));
}

TEST_CASE("fast_marching: on plane cuts, the base mesh's face geometry gives the same distances bit for bit", "[geom][field][source]") {
  // The screening of `source = auto` marches every candidate's cut with the coarse mesh's face geometry.
  const Mesh m = surface(SurfaceKind::hemisphere, {{"radius", 20}}, 2.0);
  const detail::BaseFaceGeometry base(m);
  const Eigen::Vector3d near = m.vertex(m.vertices() / 2);
  // The last plane passes 1e-4 mm from a vertex: the cut snaps it onto the plane, so its faces' geometry is new.
  const std::vector<std::pair<Point3, Point3>> planes = {
      {{1, 0, 0}, {1.3, -0.7, 5}},
      {{0.3, 0.9, 0.1}, {1.3, -0.7, 5}},
      {{0.2, -0.4, 1}, {1.3, -0.7, 5}},
      {{0.1, 0, 1}, {near.x(), near.y(), near.z() + 1e-4}}};
  int split = 0, snapped = 0;
  for (const auto& [n, p] : planes) {
    SourceSpec s = plane_x0();
    s.normal = n;
    s.point = p;
    const SourceCut cut = cut_source(m, s);
    const Eigen::VectorXd want = fast_marching(cut.mesh, cut.source);
    const Eigen::VectorXd got = base.fast_marching(cut.mesh, detail::vertex_face_rows(cut.mesh), cut.source);
    REQUIRE(got.size() == want.size());
    for (int v = 0; v < want.size(); ++v) REQUIRE(got[v] == want[v]);
    // The faces in another order than the base's (no face matched after the first miss): the same too.
    Mesh shuffled = cut.mesh;
    shuffled.F = cut.mesh.F.colwise().reverse();
    const Eigen::VectorXd again = base.fast_marching(shuffled, detail::vertex_face_rows(shuffled), cut.source);
    const Eigen::VectorXd plain = fast_marching(shuffled, cut.source);
    for (int v = 0; v < plain.size(); ++v) REQUIRE(again[v] == plain[v]);
    split += cut.mesh.faces() > m.faces();
    snapped += cut.mesh.V.topRows(m.vertices()) != m.V;
  }
  CHECK(split == 4);    // every plane split faces: not every face is the base's
  CHECK(snapped == 1);  // the last plane moved a base vertex
}

TEST_CASE("geodesic_distance: hemisphere from x = 0 is R asin(|x| / R) to 0.05 %", "[geom][field]") {
  const double R = 30;
  Mesh m = surface(SurfaceKind::hemisphere, {{"radius", R}}, 1.0);
  SourceCut cut = cut_source(m, plane_x0());
  Eigen::VectorXd D = geodesic_distance(cut.mesh, cut.source);
  Eigen::VectorXd E(D.size());
  for (int v = 0; v < cut.mesh.vertices(); ++v) E[v] = R * std::asin(std::min(1.0, std::abs(cut.mesh.V(v, 0)) / cut.mesh.vertex(v).norm()));
  auto [mean, mx] = rel_error(D, E, 1.0);
  INFO("mean " << mean << " max " << mx);
  CHECK(mean < 0.0005);
  // Plain fast marching is first order and visibly worse: Richardson is doing the work.
  auto [fm_mean, fm_max] = rel_error(fast_marching(cut.mesh, cut.source), E, 1.0);
  CHECK(fm_mean > 3 * mean);
}

TEST_CASE("geodesic_distance: matches CGAL's exact geodesics on small meshes", "[geom][field][oracle]") {
  struct Case {
    const char* name;
    Mesh mesh;
    SourceSpec source;
  };
  SourceSpec point;
  point.kind = SourceKind::point;
  point.points = {{-20, -12, 0}};
  std::vector<Case> cases;
  cases.push_back({"hemisphere, plane", surface(SurfaceKind::hemisphere, {{"radius", 25}}, 2.0), plane_x0()});
  cases.push_back({"saddle, plane", surface(SurfaceKind::saddle, {{"width", 50}, {"height", 40}, {"depth", 8}}, 2.0), plane_x0()});
  cases.push_back({"triple peak, plane", surface(SurfaceKind::triple_peak, {{"width", 60}, {"height", 40}, {"peak", 12}}, 2.0), plane_x0()});
  cases.push_back({"saddle, point", surface(SurfaceKind::saddle, {{"width", 50}, {"height", 40}, {"depth", 8}}, 2.0), point});
  for (auto& c : cases) {
    SourceCut cut = cut_source(c.mesh, c.source);
    INFO(c.name << ": " << cut.mesh.faces() << " faces");
    REQUIRE(cut.mesh.faces() < 6000);
    Eigen::VectorXd D = geodesic_distance(cut.mesh, cut.source);
    Eigen::VectorXd E = exact_geodesic_distance(cut.mesh, cut.source);
    auto [mean, mx] = rel_error(D, E, 2.0);
    INFO("mean relative error " << mean << ", max " << mx);
    CHECK(mean < 0.001);  // measured 0.016-0.049 % (docs/geometry.md)
    CHECK(mx < 0.05);
  }
}

TEST_CASE("topology: the subdivision's topology derived from the coarse one is the built one", "[geom][topology]") {
  std::vector<Mesh> meshes;
  meshes.push_back(surface(SurfaceKind::hemisphere, {{"radius", 12}}, 2.0));
  meshes.push_back(surface(SurfaceKind::triple_peak, {{"width", 40}, {"height", 30}, {"peak", 10}}, 2.0));
  meshes.push_back(cut_source(surface(SurfaceKind::plate, {{"width", 13}, {"height", 7}}, 1.5), plane_x0()).mesh);
  meshes.push_back(read_mesh_file(weave::test::source_path("examples/meshes/triple_peak.obj"), 6.5, {}).mesh);
  for (const Mesh& m : meshes) {
    const detail::Topology t(m);
    const Mesh fine = detail::midpoint_subdivision(m, t);
    INFO(m.faces() << " coarse faces");
    same_topology(detail::Topology::of_subdivision(m, t, fine), detail::Topology(fine));
    // Twice, as the h/4 level is made from the h/2 one.
    const detail::Topology tf = detail::Topology::of_subdivision(m, t, fine);
    const Mesh finer = detail::midpoint_subdivision(fine, tf);
    same_topology(detail::Topology::of_subdivision(fine, tf, finer), detail::Topology(finer));
    // The faces per vertex the march uses, derived the same way.
    for (const auto& [coarse, ct, sub] : {std::tuple{&m, &t, &fine}, std::tuple{&fine, &tf, &finer}}) {
      const detail::Csr derived = detail::vertex_face_rows_of_subdivision(*coarse, *ct), counted = detail::vertex_face_rows(*sub);
      CHECK(derived.start == counted.start);
      CHECK(derived.items == counted.items);
    }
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
    auto [mean, mx] = rel_error(D.cwiseAbs(), E, 2.0);
    INFO("mean relative error " << mean << ", max " << mx);
    CHECK(mean < 0.001);  // measured 0.016-0.049 % (docs/geometry.md)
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

namespace {

// A dart as darts = auto cuts it: the shortest edge path from interior vertex `from` to the boundary
// on its side of the source, opened with apply_dart. Returns each vertex's vertex before the cut.
std::vector<int> cut_dart_from(Mesh& m, std::vector<int>& side, int from) {
  const auto t = detail::shared_topology(m);
  const auto on_boundary = detail::boundary_vertices(m, *t);
  std::vector<char> allowed(on_boundary.size()), target(on_boundary.size());
  for (std::size_t v = 0; v < allowed.size(); ++v) {
    allowed[v] = side[v] == side[static_cast<std::size_t>(from)];
    target[v] = allowed[v] && on_boundary[v];
  }
  const auto path = detail::shortest_edge_path(m, *t, from, target, allowed);
  REQUIRE(path.size() >= 2);
  return apply_dart(m, &side, path);
}

// The largest difference between the field after a cut and the field solved in full on the cut mesh.
double after_cut_error(const Mesh& m, const SourceCut& src, const std::vector<int>& side, GeodesicField& after) {
  GeodesicField full(m, src.source, side);
  REQUIRE(full.refined() == after.refined());
  full.finish();
  REQUIRE(after.complete());
  return (after.values() - full.values()).cwiseAbs().maxCoeff();
}

// Interior vertices at least `margin` mm from the source, on one side, a fixed pseudo-random pick.
std::vector<int> random_interior(const Mesh& m, const std::vector<int>& side, const Eigen::VectorXd& D, int count, unsigned seed) {
  const auto t = detail::shared_topology(m);
  const auto on_boundary = detail::boundary_vertices(m, *t);
  std::vector<int> out;
  unsigned x = seed;
  for (int tries = 0; static_cast<int>(out.size()) < count && tries < 100000; ++tries) {
    x = x * 1664525u + 1013904223u;
    const int v = static_cast<int>((x >> 8) % static_cast<unsigned>(m.vertices()));
    if (!on_boundary[static_cast<std::size_t>(v)] && side[static_cast<std::size_t>(v)] != 0 && std::abs(D[v]) > 4.0) out.push_back(v);
  }
  return out;
}

}  // namespace

TEST_CASE("GeodesicField: after the triple peak's darts, the re-solve near the cuts equals a full solve", "[geom][field][darts]") {
  for (double scale : {6.5, 13.0}) {
    INFO("scale " << scale);
    const Mesh m0 = read_mesh_file(weave::test::source_path("examples/meshes/triple_peak.obj"), scale, {}).mesh;
    SourceCut src = cut_source(m0, plane_x0());
    Mesh m = src.mesh;
    std::vector<int> side = src.side;
    GeodesicField field(m, src.source, side, true);
    REQUIRE(field.refined());
    const auto ext = interior_extrema(m, field.values(), 0.02 * 2.0);
    REQUIRE(ext.size() == 2);
    // Both darts in one round, as darts = auto cuts them.
    std::vector<int> original(static_cast<std::size_t>(m.vertices()));
    std::iota(original.begin(), original.end(), 0);
    for (const auto& e : ext) {
      const auto copied = cut_dart_from(m, side, e.vertex);
      for (std::size_t v = original.size(); v < copied.size(); ++v) original.push_back(original[static_cast<std::size_t>(copied[v])]);
    }
    const int nv_half_before = static_cast<int>(m0.vertices());  // a lower bound of h/2's vertices
    GeodesicField after(m, src.source, side, std::move(field), original);
    CHECK(after_cut_error(m, src, side, after) <= 1e-9);
    // h/2 was re-solved near the cuts only; h/4, not solved before the cut, in full.
    CHECK(after.resolved()[1] > 0);
    CHECK(after.resolved()[1] < nv_half_before);
    CHECK(after.resolved()[2] == -1);
    // A second round (a random dart after the first): h/4 now re-solved near the cut too.
    const auto picks = random_interior(m, side, after.values(), 1, 7u);
    REQUIRE(picks.size() == 1);
    const auto copied = cut_dart_from(m, side, picks[0]);
    GeodesicField again(m, src.source, side, std::move(after), copied);
    CHECK(after_cut_error(m, src, side, again) <= 1e-9);
    CHECK(again.resolved()[2] > 0);
    CHECK(again.resolved()[2] < 4 * nv_half_before);
  }
}

TEST_CASE("GeodesicField: after random darts, the re-solve near the cuts equals a full solve", "[geom][field][darts]") {
  struct Case {
    const char* name;
    Mesh mesh;
  };
  std::vector<Case> cases;
  cases.push_back({"hemisphere", surface(SurfaceKind::hemisphere, {{"radius", 30}}, 1.5)});
  cases.push_back({"saddle", surface(SurfaceKind::saddle, {{"width", 60}, {"height", 40}, {"depth", 8}}, 1.5)});
  cases.push_back({"vest front", read_mesh_file(weave::test::source_path("examples/meshes/mannequin_front.obj"), 6.5, {}).mesh});
  for (auto& c : cases) {
    for (unsigned seed : {1u, 2u, 3u, 4u}) {
      INFO(c.name << ", seed " << seed);
      SourceCut src = cut_source(c.mesh, plane_x0());
      Mesh m = src.mesh;
      std::vector<int> side = src.side;
      GeodesicField field(m, src.source, side, true);
      field.finish();
      // One or two darts from random interior vertices (the second on the mesh the first cut).
      const int darts = 1 + static_cast<int>(seed % 2);
      std::vector<int> original(static_cast<std::size_t>(m.vertices()));
      std::iota(original.begin(), original.end(), 0);
      for (int v : random_interior(m, side, field.values(), darts, seed)) {
        if (detail::boundary_vertices(m, *detail::shared_topology(m))[static_cast<std::size_t>(v)]) continue;
        const auto copied = cut_dart_from(m, side, v);
        for (std::size_t u = original.size(); u < copied.size(); ++u) original.push_back(original[static_cast<std::size_t>(copied[u])]);
      }
      const bool refined = field.refined();
      GeodesicField after(m, src.source, side, std::move(field), original);
      if (after.refined() != refined) continue;  // the decision was made anew: nothing to compare
      CHECK(after_cut_error(m, src, side, after) <= 1e-9);
      CHECK(after.resolved()[1] > 0);
      CHECK(after.resolved()[1] < m.vertices());  // fewer than the coarse level's vertices: local
    }
  }
}

TEST_CASE("GeodesicField: a mesh too large to subdivide re-solves its one level after a cut", "[geom][field][darts]") {
  // Above 600k faces the field is one fast-marching level without face frames (the 957k-face row).
  Mesh plate = surface(SurfaceKind::plate, {{"width", 620}, {"height", 500}}, 1.0);
  REQUIRE(plate.faces() > 600000);
  SourceCut src = cut_source(plate, plane_x0());
  Mesh m = src.mesh;
  std::vector<int> side = src.side;
  GeodesicField field(m, src.source, side, true);
  REQUIRE(field.complete());
  const auto picks = random_interior(m, side, field.values(), 1, 11u);
  REQUIRE(picks.size() == 1);
  const auto original = cut_dart_from(m, side, picks[0]);
  GeodesicField after(m, src.source, side, std::move(field), original);
  CHECK(after_cut_error(m, src, side, after) <= 1e-9);
  CHECK(after.resolved()[0] > 0);
  CHECK(after.resolved()[0] < m.vertices() / 2);
}

TEST_CASE("topology: a mesh's shared topology is kept until release_caches, and what was returned stays valid", "[geom][topology]") {
  const Mesh m = surface(SurfaceKind::hemisphere, {{"radius", 30}}, 3.0);
  const auto first = detail::shared_topology(m);
  CHECK(detail::shared_topology(m) == first);  // kept: the same one again
  const auto edges = first->edges;
  release_caches();
  const auto again = detail::shared_topology(m);
  CHECK(again != first);           // built anew after the release
  CHECK(first->edges == edges);    // the one held is untouched
  CHECK(again->edges == edges);
}

TEST_CASE("topology: a large mesh's edges, faces per edge, edges per face and faces per vertex are those of the definition", "[geom][topology]") {
  // Past 20000 faces the buckets are sorted and numbered on both cores: against the definition
  // (edges in (lower, higher) order, each edge's faces in increasing order, face_edges(f, i) the
  // edge opposite corner i), on a hemisphere with its faces shuffled so that vertex ids are not in
  // face order.
  Mesh m = surface(SurfaceKind::hemisphere, {{"radius", 60}}, 0.8);
  REQUIRE(m.faces() > 20000);
  std::vector<int> order(static_cast<std::size_t>(m.faces()));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(5);
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::MatrixXi F(m.F.rows(), 3);
  for (int f = 0; f < m.faces(); ++f) F.row(f) = m.F.row(order[static_cast<std::size_t>(f)]);
  m.F = F;
  std::map<std::pair<int, int>, std::vector<int>> faces_of;
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = m.F(f, (i + 1) % 3), b = m.F(f, (i + 2) % 3);
      faces_of[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  const detail::Topology t(m);
  REQUIRE(t.edges.size() == faces_of.size());
  std::size_t e = 0, wrong_edges = 0, wrong_faces = 0;
  for (const auto& [ends, faces] : faces_of) {
    const auto row = t.edge_faces[e];
    wrong_edges += t.edges[e][0] != ends.first || t.edges[e][1] != ends.second || std::vector<int>(row.begin(), row.end()) != faces;
    ++e;
  }
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const auto& ed = t.edges[static_cast<std::size_t>(t.face_edges(f, i))];
      const int a = m.F(f, (i + 1) % 3), b = m.F(f, (i + 2) % 3);
      wrong_faces += ed[0] != std::min(a, b) || ed[1] != std::max(a, b);
    }
  CHECK(wrong_edges == 0);
  CHECK(wrong_faces == 0);
  // Faces per vertex (both halves of the faces counted and placed at once): each vertex's faces in
  // increasing order.
  std::vector<std::vector<int>> faces_at(static_cast<std::size_t>(m.vertices()));
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) faces_at[static_cast<std::size_t>(m.F(f, i))].push_back(f);
  std::size_t wrong_rows = 0;
  for (std::size_t v = 0; v < faces_at.size(); ++v) {
    const auto row = t.vertex_faces[v];
    wrong_rows += std::vector<int>(row.begin(), row.end()) != faces_at[v];
  }
  CHECK(wrong_rows == 0);
  CHECK(detail::vertex_face_rows(m).start == t.vertex_faces.start);
}

TEST_CASE("topology: a large mesh's mean edge is the one sum in face order, bit for bit", "[geom][topology]") {
  // Past 20000 faces the second half's lengths are made on the other core and added after the
  // first half's: the same additions in the same order as the definition's loop. Vertices jittered
  // so that the lengths differ in their last bits (an addition in another order would show).
  Mesh m = surface(SurfaceKind::hemisphere, {{"radius", 60}}, 0.8);
  REQUIRE(m.faces() > 20000);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) m.V(v, c) += jitter(rng);
  double s = 0;
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) s += (m.vertex(m.F(f, i)) - m.vertex(m.F(f, (i + 1) % 3))).norm();
  const double want = s / (3.0 * m.faces());
  const double got = detail::mean_edge_length(m);
  CHECK(std::bit_cast<std::uint64_t>(got) == std::bit_cast<std::uint64_t>(want));
  // The halves' sums added at the end instead (another order) differ: the check above can fail.
  double a = 0, b = 0;
  const int mid = m.faces() / 2;
  for (int f = 0; f < m.faces(); ++f)
    for (int i = 0; i < 3; ++i) (f < mid ? a : b) += (m.vertex(m.F(f, i)) - m.vertex(m.F(f, (i + 1) % 3))).norm();
  CHECK(std::bit_cast<std::uint64_t>((a + b) / (3.0 * m.faces())) != std::bit_cast<std::uint64_t>(want));
}
