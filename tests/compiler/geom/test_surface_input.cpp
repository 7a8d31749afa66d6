// Tests of mesh input (CGAL plain readers, located parse errors) and the surface checks, one bad-mesh class each.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "data_path.hpp"
#include "user_error.hpp"
#include "weave/geom/check_surface.hpp"
#include "weave/geom/parametric_surface.hpp"
#include "weave/geom/read_mesh_file.hpp"
#include "weave/geom/remesh_surface.hpp"
#include "weave/geom/repair_mesh.hpp"
#include "weave/lang/surfaces.hpp"

using namespace weave::geom;
using weave::test::data_path;
using weave::test::user_error;
using weave::test::source_path;

namespace {

const weave::diag::Location recipe{"piece.weave", 4, 11};


// A strip of faces k, k + 1, k + 2 over the vertices V, as a mesh file.
MeshFile strip_of(const Eigen::MatrixXd& V) {
  MeshFile f;
  f.mesh.V = V;
  const auto n = static_cast<int>(V.rows());
  f.mesh.F.resize(n - 2, 3);
  for (int k = 0; k + 2 < n; ++k) f.mesh.F.row(k) << k, k + 1, k + 2;
  return f;
}

// How many of strip_of(V)'s faces keep an area once each vertex v is replaced by rep[v].
int kept_faces(const Eigen::MatrixXd& V, const std::vector<int>& rep) {
  int kept = 0;
  for (std::size_t k = 0; k + 2 < rep.size(); ++k) {
    const int a = rep[k], b = rep[k + 1], c = rep[k + 2];
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d pa = V.row(a), pb = V.row(b), pc = V.row(c);
    const double lmax = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
    kept += (pb - pa).cross(pc - pa).norm() > 1e-10 * lmax;
  }
  return kept;
}

// Reads and checks a test mesh; returns the error text.
std::string check_file(const std::string& rel) {
  return user_error([&] {
    MeshFile f = read_mesh_file(data_path(rel), 1.0, recipe);
    check_surface(f.mesh, recipe, &f);
  });
}

}  // namespace

TEST_CASE("read_mesh_file: OBJ, OFF, PLY and STL give the same square, scaled to mm", "[geom][input]") {
  for (const char* name : {"geom/square.off", "geom/square.ply", "geom/square.stl", "geom/quad.obj"}) {
    INFO(name);
    MeshFile f = read_mesh_file(data_path(name), 6.5, recipe);
    CHECK(f.mesh.vertices() == 4);
    CHECK(f.mesh.faces() == 2);
    CHECK(f.mesh.V.colwise().maxCoeff().head<2>().isApprox(Eigen::RowVector2d(6.5, 6.5)));
    SurfaceStats st = check_surface(f.mesh, recipe, &f);
    CHECK(st.euler == 1);
    CHECK(st.boundary_loops == 1);
  }
  MeshFile obj = read_mesh_file(data_path("geom/square.obj"), 1.0, recipe);
  CHECK(obj.face_line.front() == 11);
  SurfaceStats st = check_surface(obj.mesh, recipe, &obj);
  CHECK(st.vertices == 9);
  CHECK(st.edges == 16);
  CHECK(st.faces == 8);
}

TEST_CASE("read_mesh_file: parse errors are located at FILE:LINE", "[geom][input]") {
  std::string e = check_file("geom/bad_vertex.obj");
  CHECK_THAT(e, Catch::Contains("bad_vertex.obj:4:1: error: vertex needs three numbers"));
  e = check_file("geom/bad_index.obj");
  CHECK_THAT(e, Catch::Contains("bad_index.obj:5:1: error: face refers to vertex 7 but only 3 vertices"));
  e = check_file("geom/bad_index.off");
  CHECK_THAT(e, Catch::Contains("bad_index.off:8:1: error: face refers to vertex `4`"));
}

TEST_CASE("read_mesh_file: non-finite coordinates are refused at their line", "[geom][input]") {
  std::string e = check_file("geom/huge_vertex.obj");
  CHECK_THAT(e, Catch::Contains("huge_vertex.obj:3:1: error: vertex coordinate `1e309` is out of range"));
  CHECK_THAT(e, Catch::Contains("finite number"));
  e = check_file("geom/inf_vertex.obj");
  CHECK_THAT(e, Catch::Contains("inf_vertex.obj:4:1: error: vertex coordinate `inf` is not finite"));
  e = check_file("geom/nan_vertex.obj");
  CHECK_THAT(e, Catch::Contains("nan_vertex.obj:5:1: error: vertex coordinate `nan` is not finite"));
  e = check_file("geom/nan_vertex.off");
  CHECK_THAT(e, Catch::Contains("nan_vertex.off:5:1: error: vertex coordinate `nan` is not finite"));
}

TEST_CASE("read_mesh_file: a file without vertices or faces says which and where", "[geom][input]") {
  std::string e = check_file("geom/no_faces.obj");
  CHECK_THAT(e, Catch::Contains("no_faces.obj:4:1: error: the file has 3 vertices but no face line"));
  e = check_file("geom/no_vertices.obj");
  CHECK_THAT(e, Catch::Contains("no_vertices.obj:1:1: error: no vertex line (`v X Y Z`) in this file"));
  CHECK_THAT(e, !Catch::Contains("not a readable"));
}

TEST_CASE("check_surface: a fin on an interior edge names the edge's vertices and the fin's line", "[geom][checks]") {
  std::string e = check_file("geom/fin_interior.obj");
  CHECK_THAT(e, Catch::Contains("is not manifold: 1 edge is shared by more than two faces (the first joins vertices 107 and 128, "
                                "at [-15.0, -27.0, 0.0] and [-12.0, -27.0, 0.0] mm)"));
  CHECK_THAT(e, Catch::Contains("delete the extra faces"));
  CHECK_THAT(e, Catch::Contains("fin_interior.obj:1244: note: first face on a non-manifold edge is here"));
  CHECK_THAT(e, !Catch::Contains("oriented"));
}

TEST_CASE("read_mesh_file: unknown format and missing file are refused at the recipe", "[geom][input]") {
  std::string e = user_error([] { read_mesh_file(data_path("geom/square.xyz"), 1.0, recipe); });
  CHECK_THAT(e, Catch::StartsWith("piece.weave:4:11: error: cannot read") && Catch::Contains("unknown mesh format `.xyz`"));
  e = user_error([] { read_mesh_file(data_path("geom/missing.obj"), 1.0, recipe); });
  CHECK_THAT(e, Catch::StartsWith("piece.weave:4:11: error: cannot read mesh") && Catch::Contains("the file does not exist"));
  e = user_error([] { read_mesh_file(data_path("geom/square.obj"), 0.0, recipe); });
  CHECK_THAT(e, Catch::Contains("mesh scale must be positive"));
}

TEST_CASE("check_surface: every bad-mesh class has its message, count and hint", "[geom][checks]") {
  struct Case {
    const char* file;
    const char* message;
  };
  const Case cases[] = {
      {"geom/degenerate.obj", "has 1 degenerate face (repeated vertex or zero area) among 9 faces; remove them"},
      {"geom/zero_area.obj", "has 1 degenerate face"},
      {"geom/duplicate.obj", "has 1 duplicate face (same three vertices as another face); delete the copies"},
      {"geom/nonmanifold_edge.obj", "is not manifold: 1 edge is shared by more than two faces"},
      {"geom/bowtie.obj", "is not manifold: 1 vertex is a point where separate sheets touch (bow-tie)"},
      {"geom/flipped.obj", "is not consistently oriented: 3 edges lie between faces with opposite normals; re-orient"},
      {"geom/two_pieces.obj", "has 2 separate pieces (faces per piece: 1, 1)"},
      {"geom/closed.obj", "is closed (no boundary; V - E + F = 2): the weaving needs a disk"},
      {"geom/annulus.obj", "is not a disk: it has 2 boundary loops (V - E + F = 0, an annulus)"},
  };
  for (const auto& c : cases) {
    INFO(c.file);
    std::string e = check_file(c.file);
    CHECK_THAT(e, Catch::StartsWith("piece.weave:4:11: error: mesh `"));
    CHECK_THAT(e, Catch::Contains(c.message));
  }
}

TEST_CASE("check_surface: the first bad face is pointed at in the mesh file", "[geom][checks]") {
  CHECK_THAT(check_file("geom/degenerate.obj"), Catch::Contains("degenerate.obj:19: note: first degenerate face is here"));
  CHECK_THAT(check_file("geom/duplicate.obj"), Catch::Contains("duplicate.obj:19: note: first duplicate face is here"));
}

TEST_CASE("check_surface: the skull cap (an annulus) is refused with a dart suggested", "[geom][checks][shared]") {
  std::string e = user_error([] {
    MeshFile f = read_mesh_file(source_path("examples/meshes/skullcap.obj"), 6.5, recipe);
    check_surface(f.mesh, recipe, &f);
  });
  CHECK_THAT(e, Catch::Contains("skullcap.obj` is not a disk: it has 2 boundary loops"));
  CHECK_THAT(e, Catch::Contains("an annulus"));
  CHECK_THAT(e, Catch::Contains("dart"));
}

TEST_CASE("check_surface: the shared disk meshes pass", "[geom][checks][shared]") {
  for (const char* name : {"mannequin_front", "mannequin_back", "triple_peak"}) {
    INFO(name);
    MeshFile f = read_mesh_file(source_path(std::string("examples/meshes/") + name + ".obj"), 6.5, recipe);
    SurfaceStats st = check_surface(f.mesh, recipe, &f);
    CHECK(st.euler == 1);
    CHECK(st.boundary_loops == 1);
    CHECK(st.components == 1);
  }
}

TEST_CASE("parametric_surface: every stdlib surface is a well-shaped disk", "[geom][parametric]") {
  struct Case {
    SurfaceKind kind;
    std::map<std::string, double> params;
  };
  const Case cases[] = {
      {SurfaceKind::hemisphere, {{"radius", 30}}},
      {SurfaceKind::cap, {{"radius", 30}, {"angle", 60}}},
      {SurfaceKind::cylinder, {{"radius", 20}, {"angle", 120}, {"length", 40}}},
      {SurfaceKind::plate, {{"width", 40}, {"height", 30}}},
      {SurfaceKind::saddle, {{"width", 40}, {"height", 30}, {"depth", 5}}},
      {SurfaceKind::triple_peak, {{"width", 60}, {"height", 40}, {"peak", 15}}},
  };
  const double h = 2.0;
  for (const auto& c : cases) {
    SurfaceSpec s;
    s.kind = c.kind;
    s.params = c.params;
    s.where = recipe;
    Mesh m = parametric_surface(s, h);
    INFO("kind " << static_cast<int>(c.kind) << ", " << m.faces() << " faces");
    SurfaceStats st = check_surface(m, recipe);
    CHECK(st.euler == 1);
    CHECK(st.boundary_loops == 1);
    // Near-uniform, well-shaped: edges within [0.3 h, 2 h], no angle below 15 degrees.
    double lmin = 1e9, lmax = 0, min_angle = 180;
    for (int f = 0; f < m.faces(); ++f)
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d a = m.vertex(m.F(f, i)), b = m.vertex(m.F(f, (i + 1) % 3)), cc = m.vertex(m.F(f, (i + 2) % 3));
        lmin = std::min(lmin, (b - a).norm());
        lmax = std::max(lmax, (b - a).norm());
        min_angle = std::min(min_angle, std::acos((b - a).normalized().dot((cc - a).normalized())) * 180 / 3.14159265358979);
      }
    CHECK(lmin > 0.3 * h);
    CHECK(lmax < 2.0 * h);
    CHECK(min_angle > 15);
  }
}

// check_surface's outcome as text: its error, or the stats it measured.
std::string check_outcome(const Mesh& m, Scans scans) {
  SurfaceStats st;
  const std::string e = user_error([&] { st = check_surface(m, recipe, nullptr, true, scans); });
  if (!e.empty()) return e;
  return fmt::format("V {} E {} F {} euler {} loops {} components {} genus {}", st.vertices, st.edges, st.faces, st.euler,
                     st.boundary_loops, st.components, st.genus);
}

TEST_CASE("parametric_surface: the rings and grids pass every skipped scan across their parameter range", "[geom][parametric][checks]") {
  // Each kind whose mesh is valid by construction, at the catalogue's extremes (lengths 1e-3 to 1e5 mm,
  // angles near 0 and near their bound) and between, meshed with edges from above the surface's extent to
  // 1/40 of it: the full scans must say what Scans::by_construction says (the degenerate scan both run).
  struct Case {
    SurfaceKind kind;
    std::vector<std::pair<std::string, std::vector<double>>> params;
  };
  const std::vector<double> lengths{1e-3, 1, 46, 1e5};
  const Case cases[] = {
      {SurfaceKind::hemisphere, {{"radius", {1e-3, 1, 30, 46, 92, 1e5}}}},
      {SurfaceKind::cap, {{"radius", lengths}, {"angle", {1e-3, 1, 60, 90, 150, 179.999}}}},
      {SurfaceKind::cylinder, {{"radius", lengths}, {"angle", {1e-3, 120, 359.999}}, {"length", lengths}}},
      {SurfaceKind::plate, {{"width", lengths}, {"height", lengths}}},
  };
  int meshes = 0, clean = 0;
  for (const auto& c : cases) {
    REQUIRE(combinatorics_by_construction(c.kind));
    const auto& info = weave::lang::surface_info(c.kind);
    // Every combination of the listed values.
    std::vector<std::size_t> at(c.params.size(), 0);
    for (bool more = true; more;) {
      SurfaceSpec s;
      s.kind = c.kind;
      s.where = recipe;
      for (std::size_t i = 0; i < at.size(); ++i) s.params[c.params[i].first] = c.params[i].second[at[i]];
      const double extent = info.extent(s.params);
      for (double k : {0.5, 3.0, 40.0}) {
        const Mesh m = parametric_surface(s, extent / k);
        std::string params;
        for (const auto& [name, v] : s.params) params += fmt::format("{} = {} ", name, v);
        INFO(info.name << ": " << params << "edge " << extent / k << " mm, " << m.faces() << " faces");
        const std::string full = check_outcome(m, Scans::all);
        CHECK(full == check_outcome(m, Scans::by_construction));
        ++meshes;
        clean += full.find("error") == std::string::npos;
      }
      more = false;
      for (std::size_t i = 0; i < at.size() && !more; ++i) {
        if (++at[i] < c.params[i].second.size()) more = true;
        else at[i] = 0;
      }
    }
  }
  // All but the thinnest are clean (279 of 282 today): the cylinder of radius 1e-3 mm, angle 1e-3 degrees and
  // length 1e5 mm has degenerate faces at every edge, which both find.
  CHECK(meshes == 3 * (6 + 4 * 6 + 4 * 3 * 4 + 4 * 4));
  CHECK(clean > meshes * 3 / 4);
  for (SurfaceKind k : {SurfaceKind::saddle, SurfaceKind::triple_peak, SurfaceKind::mesh_file}) CHECK(!combinatorics_by_construction(k));
}

TEST_CASE("check_surface: Scans::by_construction skips what the construction guarantees and nothing else", "[geom][checks]") {
  SurfaceSpec s;
  s.kind = SurfaceKind::hemisphere;
  s.params = {{"radius", 30}};
  s.where = recipe;
  const Mesh good = parametric_surface(s, 3);
  // A flipped face: only the full scans see it (which is why only generated meshes may skip them).
  Mesh flipped = good;
  std::swap(flipped.F(5, 1), flipped.F(5, 2));
  CHECK_THAT(check_outcome(flipped, Scans::all), Catch::Contains("is not consistently oriented"));
  CHECK(check_outcome(flipped, Scans::by_construction) == check_outcome(good, Scans::all));
  // A zero-area face: both find it, with the same message.
  Mesh flat = good;
  flat.V.row(flat.F(7, 0)) = 0.5 * (flat.V.row(flat.F(7, 1)) + flat.V.row(flat.F(7, 2)));
  const std::string e = check_outcome(flat, Scans::all);
  CHECK_THAT(e, Catch::Contains("degenerate face"));
  CHECK(check_outcome(flat, Scans::by_construction) == e);
}

TEST_CASE("check_surface: Scans::after_repair says what every scan says on a repaired mesh", "[geom][checks]") {
  // Each bad-mesh class and the good square, repaired as the pipeline reads them: the same outcome
  // (message or stats) with or without the degenerate scan, which repair made redundant.
  for (const char* rel : {"geom/square.obj", "geom/degenerate.obj", "geom/zero_area.obj", "geom/duplicate.obj",
                          "geom/nonmanifold_edge.obj", "geom/bowtie.obj", "geom/flipped.obj", "geom/two_pieces.obj",
                          "geom/closed.obj", "geom/annulus.obj", "geom/fin_interior.obj"}) {
    INFO(rel);
    const RepairedMesh r = repair_mesh(read_mesh_file(data_path(rel), 1.0, recipe));
    CHECK(check_outcome(r.file.mesh, Scans::after_repair) == check_outcome(r.file.mesh, Scans::all));
  }
  // Not repaired, a degenerate face goes unseen by it: only for what repair_mesh returned.
  const MeshFile raw = read_mesh_file(data_path("geom/degenerate.obj"), 1.0, recipe);
  CHECK_THAT(check_outcome(raw.mesh, Scans::all), Catch::Contains("degenerate face"));
  CHECK_THAT(check_outcome(raw.mesh, Scans::after_repair), !Catch::Contains("degenerate face"));
}

TEST_CASE("parametric_surface: missing and out-of-range parameters are refused at the recipe", "[geom][parametric]") {
  SurfaceSpec s;
  s.kind = SurfaceKind::cap;
  s.where = recipe;
  s.params = {{"radius", 30}};
  CHECK_THAT(user_error([&] { parametric_surface(s, 1.0); }), Catch::Contains("piece.weave:4:11: error: cap needs `angle`"));
  s.params = {{"radius", -3}, {"angle", 40}};
  CHECK_THAT(user_error([&] { parametric_surface(s, 1.0); }), Catch::Contains("`radius` = -3 is out of range"));
  s.params = {{"radius", 30}, {"angle", 180}};
  CHECK_THAT(user_error([&] { parametric_surface(s, 1.0); }), Catch::Contains("closed sphere"));
}

TEST_CASE("remesh_surface: isotropic to the target, boundary vertices kept", "[geom][remesh]") {
  MeshFile f = read_mesh_file(data_path("geom/square.obj"), 10.0, recipe);  // 20 mm square, 10 mm edges
  CHECK(needs_remesh(f.mesh, 1.0));
  CHECK(!needs_remesh(f.mesh, 8.0));  // diagonals 14 mm < 16
  Mesh r = remesh_surface(f.mesh, 1.0);
  SurfaceStats st = check_surface(r, recipe);
  CHECK(st.euler == 1);
  CHECK(r.faces() > 600);
  for (int v = 0; v < f.mesh.vertices(); ++v) {
    if (v == 4) continue;  // the centre vertex is interior: free to move
    Eigen::Index best;
    (r.V.rowwise() - f.mesh.V.row(v)).rowwise().squaredNorm().minCoeff(&best);
    CHECK((r.V.row(best) - f.mesh.V.row(v)).norm() < 1e-9);
  }
  CHECK(!needs_remesh(r, 1.0));
}

TEST_CASE("repair_mesh: unused vertices dropped, coincident ones welded, zero-area faces dropped", "[geom][input]") {
  // The 3 x 3 square plus a vertex no face uses, a copy of vertex 5 (1e-9 mm off) used by two
  // faces, and a face that the weld makes degenerate.
  MeshFile f = read_mesh_file(data_path("geom/square.obj"), 1.0, recipe);
  REQUIRE(f.mesh.vertices() == 9);
  REQUIRE(f.mesh.faces() == 8);
  const RepairedMesh plain = repair_mesh(f);
  CHECK_FALSE(plain.repairs.any());
  CHECK(plain.file.mesh.V == f.mesh.V);
  CHECK(plain.file.mesh.F == f.mesh.F);

  MeshFile g = f;
  g.mesh.V.conservativeResize(11, 3);
  g.mesh.V.row(9) << 500, 0, 0;                              // unused
  g.mesh.V.row(10) = f.mesh.V.row(4) + Eigen::RowVector3d(1e-9, 0, 0);  // a copy of the centre
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 3; ++c)
      if (g.mesh.F(r, c) == 4 && r >= 4) g.mesh.F(r, c) = 10;  // the second half of the faces use the copy
  g.mesh.F.conservativeResize(9, 3);
  g.mesh.F.row(8) << 4, 10, 0;  // a sliver between the centre and its copy
  g.face_line.push_back(99);
  const RepairedMesh r = repair_mesh(g);
  CHECK(r.repairs.unused_vertices == 1);
  CHECK(r.repairs.welded_vertices == 1);
  CHECK(r.repairs.zero_area_faces == 1);
  CHECK(r.repairs.describe() == "dropped 1 unused vertex, welded 1 coincident vertex (within 2.83e-06 mm), dropped 1 "
                                "zero-area face");
  CHECK(r.file.mesh.V == f.mesh.V);  // the copy and the stray vertex gone, the rest in file order
  CHECK(r.file.mesh.F == f.mesh.F);
  CHECK(r.file.face_line == f.face_line);
  const SurfaceStats st = check_surface(r.file.mesh, recipe, &r.file);
  CHECK(st.euler == 1);
  // Without the weld, the sliver and the copy make edges of three faces: refused.
  CHECK_THAT(user_error([&] { check_surface(g.mesh, recipe, &g); }), Catch::Contains("is not manifold"));
}

TEST_CASE("repair_mesh: far-away and huge coordinates do not overflow the weld grid", "[geom][input]") {
  MeshFile f = read_mesh_file(data_path("geom/square.obj"), 1.0, recipe);
  f.mesh.V.col(0).array() += 1e15;  // a mesh far from the origin: cells are counted from its corner
  f.mesh.V.conservativeResize(10, 3);
  f.mesh.V.row(9) << 1e300, 0, 0;   // unused
  const RepairedMesh r = repair_mesh(f);
  CHECK(r.repairs.unused_vertices == 1);
  CHECK(r.repairs.welded_vertices == 0);
  CHECK(r.file.mesh.vertices() == 9);
}

TEST_CASE("check_surface: duplicate faces are counted and the first pointed at as a sort of the faces finds them", "[geom][checks]") {
  // A 6 x 6 grid (72 faces), then copies of random faces (any rotation or orientation, some several
  // times) and zero-area faces on the same vertices, the whole shuffled: the count and the first
  // duplicate (the least face with an earlier copy that has area) against sorting every face's vertices.
  std::mt19937 rng(23);
  for (int round = 0; round < 20; ++round) {
    INFO("round " << round);
    const int n = 6;
    std::vector<std::array<int, 3>> F;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
        F.push_back({a, b, d});
        F.push_back({a, d, c});
      }
    const auto base = F.size();
    const int copies = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < copies; ++k) {
      std::array<int, 3> f = F[rng() % base];
      std::rotate(f.begin(), f.begin() + rng() % 3, f.end());
      if (rng() % 2) std::swap(f[1], f[2]);
      F.push_back(f);
    }
    F.push_back({F[0][0], F[0][0], F[0][1]});  // a repeated vertex: degenerate, not a duplicate
    std::shuffle(F.begin(), F.end(), rng);
    Mesh m;
    m.V.resize((n + 1) * (n + 1), 3);
    for (int v = 0; v < m.V.rows(); ++v) m.V.row(v) << v % (n + 1), v / (n + 1), 0;
    m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
    for (std::size_t f = 0; f < F.size(); ++f) m.F.row(static_cast<Eigen::Index>(f)) << F[f][0], F[f][1], F[f][2];
    MeshFile file{m, "grid.obj", {}};
    for (std::size_t f = 0; f < F.size(); ++f) file.face_line.push_back(static_cast<int>(f) + 1);

    std::vector<std::pair<std::array<int, 3>, int>> keys;
    for (std::size_t f = 0; f < F.size(); ++f) {
      std::array<int, 3> k = F[f];
      std::sort(k.begin(), k.end());
      if (k[0] != k[1] && k[1] != k[2]) keys.emplace_back(k, static_cast<int>(f));
    }
    std::sort(keys.begin(), keys.end());
    int duplicates = 0, first = -1;
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].first == keys[i - 1].first) {
        ++duplicates;
        if (first < 0 || keys[i].second < first) first = keys[i].second;
      }
    REQUIRE(duplicates == copies);
    const std::string e = user_error([&] { check_surface(file.mesh, recipe, &file); });
    CHECK_THAT(e, Catch::Contains(fmt::format("has {} duplicate face{} (same three vertices", duplicates, duplicates == 1 ? "" : "s")));
    CHECK_THAT(e, Catch::Contains(fmt::format("grid.obj:{}: note: first duplicate face is here", first + 1)));
    CHECK_THAT(e, Catch::Contains("has 1 degenerate face"));
  }
}

TEST_CASE("repair_mesh: the weld grid finds what comparing every pair of vertices finds", "[geom][input]") {
  // Clusters of vertices at 0.3 .. 1.5 weld tolerances from a centre, in every direction, among
  // scattered ones, in a box 100 mm wide: each vertex's weld target (the first representative
  // within tol in file order) against all pairs, as the number of welds and the faces kept.
  std::mt19937 rng(957);
  std::uniform_real_distribution<double> box(0, 100), unit(-1, 1), spread(0.3, 1.5);
  for (int round = 0; round < 4; ++round) {
    INFO("round " << round);
    const int n = 1500;
    Eigen::MatrixXd V(n, 3);
    V.row(0) << 0, 0, 0;
    V.row(1) << 100, 100, 100;  // the box's corners: tol = 1e-6 x its diagonal
    const double tol = 1e-6 * std::sqrt(3.0) * 100;
    for (int v = 2; v < n; ++v) {
      if (v > 2 && rng() % 3 == 0) {
        Eigen::RowVector3d d(unit(rng), unit(rng), unit(rng));
        V.row(v) = V.row(static_cast<Eigen::Index>(2 + rng() % static_cast<unsigned>(v - 2))) + spread(rng) * tol * d.normalized();
      } else {
        V.row(v) << box(rng), box(rng), box(rng);
      }
    }
    std::vector<int> rep(static_cast<std::size_t>(n));
    int welds = 0;
    for (int v = 0; v < n; ++v) {
      rep[static_cast<std::size_t>(v)] = v;
      for (int w = 0; w < v; ++w)
        if (rep[static_cast<std::size_t>(w)] == w && (V.row(v) - V.row(w)).squaredNorm() <= tol * tol) {
          rep[static_cast<std::size_t>(v)] = w;
          ++welds;
          break;
        }
    }
    REQUIRE(welds > 50);
    const RepairedMesh r = repair_mesh(strip_of(V));
    CHECK(r.repairs.weld_tolerance_mm == Approx(tol).epsilon(1e-12));
    CHECK(r.repairs.welded_vertices == welds);
    CHECK(r.file.mesh.faces() == kept_faces(V, rep));
  }
}

TEST_CASE("repair_mesh: a large mesh welded in two slabs welds as one pass in file order", "[geom][input]") {
  // Past 100000 vertices the vertices are split at a plane across the box's longest axis (here x
  // = 50: half of them on each side) and each side welded on its own core, unless a vertex has one
  // of the other side's within tol: then in one pass. Copies (0.3 .. 1.5 tol away, chains of copies
  // among them), then also pairs across the plane: each vertex's target against the definition,
  // computed from the vertices sorted by x.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> box(0, 100), unit(-1, 1), spread(0.3, 1.5);
  const int n = 120000;
  const double tol = 1e-6 * std::sqrt(3.0) * 100;
  for (const bool across : {false, true}) {
    INFO("pairs across the plane: " << across);
    Eigen::MatrixXd V(n, 3);
    V.row(0) << 0, 0, 0;
    V.row(1) << 100, 100, 100;
    for (int v = 2; v < n; ++v) {
      if (across && v % 1000 == 999) {
        V.row(v) = V.row(v - 1);  // the one before moved next to the plane, this one across it
        V(v - 1, 0) = 50 - 0.3 * tol;
        V.row(v) << 50 + 0.4 * tol, V(v - 1, 1), V(v - 1, 2);
      } else if (v > 2 && rng() % 3 == 0) {
        const Eigen::RowVector3d d(unit(rng), unit(rng), unit(rng));
        V.row(v) = V.row(static_cast<Eigen::Index>(2 + rng() % static_cast<unsigned>(v - 2))) + spread(rng) * tol * d.normalized();
      } else {
        V.row(v) << box(rng), box(rng), box(rng);
      }
    }
    // The definition: v goes into the least representative before it within tol.
    std::vector<int> by_x(static_cast<std::size_t>(n));
    std::iota(by_x.begin(), by_x.end(), 0);
    std::sort(by_x.begin(), by_x.end(), [&](int a, int b) { return V(a, 0) < V(b, 0); });
    std::vector<std::vector<int>> near(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < by_x.size(); ++i)
      for (std::size_t j = i + 1; j < by_x.size() && V(by_x[j], 0) - V(by_x[i], 0) <= tol; ++j)
        if ((V.row(by_x[i]) - V.row(by_x[j])).squaredNorm() <= tol * tol) {
          near[static_cast<std::size_t>(by_x[i])].push_back(by_x[j]);
          near[static_cast<std::size_t>(by_x[j])].push_back(by_x[i]);
        }
    std::vector<int> rep(static_cast<std::size_t>(n));
    int welds = 0, welds_across = 0;
    for (int v = 0; v < n; ++v) {
      int best = v;
      for (int w : near[static_cast<std::size_t>(v)])
        if (w < best && rep[static_cast<std::size_t>(w)] == w) best = w;
      rep[static_cast<std::size_t>(v)] = best;
      welds += best != v;
      welds_across += best != v && (V(best, 0) < 50) != (V(v, 0) < 50);
    }
    REQUIRE(welds > 1000);
    CHECK((welds_across > 50) == across);
    const RepairedMesh r = repair_mesh(strip_of(V));
    CHECK(r.repairs.welded_vertices == welds);
    CHECK(r.file.mesh.faces() == kept_faces(V, rep));
    CHECK(r.file.mesh.vertices() == n - welds);
  }
}

namespace {

// Grids of n x n squares (two faces each), the k-th placed 1000 mm beyond the one before, with all
// faces shuffled: each grid's faces lie in both halves of the face list.
MeshFile shuffled_grids(const std::vector<int>& sizes, unsigned seed) {
  std::vector<std::array<double, 3>> V;
  std::vector<std::array<int, 3>> F;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const int n = sizes[k], v0 = static_cast<int>(V.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) V.push_back({1000.0 * static_cast<double>(k) + j, static_cast<double>(i), 0});
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int a = v0 + i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
        F.push_back({a, b, d});
        F.push_back({a, d, c});
      }
  }
  std::mt19937 rng(seed);
  std::shuffle(F.begin(), F.end(), rng);
  MeshFile file;
  file.path = "grids.obj";
  file.mesh.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t v = 0; v < V.size(); ++v) file.mesh.V.row(static_cast<Eigen::Index>(v)) << V[v][0], V[v][1], V[v][2];
  file.mesh.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (std::size_t f = 0; f < F.size(); ++f) {
    file.mesh.F.row(static_cast<Eigen::Index>(f)) << F[f][0], F[f][1], F[f][2];
    file.face_line.push_back(static_cast<int>(f) + 1);
  }
  return file;
}

}  // namespace

TEST_CASE("check_surface: a large mesh's pieces, vertices and non-manifold edges as a small one's", "[geom][checks]") {
  // Past 20000 faces the pieces are joined by halves of the face list on both cores and the edges
  // between the halves after: one shuffled grid is one piece, three are three, with their sizes.
  const MeshFile one = shuffled_grids({110}, 1);
  REQUIRE(one.mesh.faces() > 20000);
  const SurfaceStats st = check_surface(one.mesh, recipe, &one);
  CHECK(st.components == 1);
  CHECK(st.vertices == 111 * 111);
  CHECK(st.euler == 1);
  const MeshFile three = shuffled_grids({3, 100, 5}, 2);
  REQUIRE(three.mesh.faces() > 20000);
  CHECK_THAT(user_error([&] { check_surface(three.mesh, recipe, &three); }),
             Catch::Contains("has 3 separate pieces (faces per piece: 20000, 50, 18)"));

  // Two fins on interior edges: the first edge in (lower, higher) vertex order is named, its last face pointed at.
  MeshFile fins = one;
  const auto nf = fins.mesh.faces();
  fins.mesh.V.conservativeResize(fins.mesh.vertices() + 2, 3);
  const int top = fins.mesh.vertices() - 2;
  fins.mesh.V.row(top) << 50.5, 50.5, 5;
  fins.mesh.V.row(top + 1) << 20.5, 20.5, 5;
  const int a = 50 * 111 + 50, b = 20 * 111 + 20;  // interior vertices; edges (a, a + 1) and (b, b + 1)
  fins.mesh.F.conservativeResize(nf + 2, 3);
  fins.mesh.F.row(nf) << a, a + 1, top;
  fins.mesh.F.row(nf + 1) << b, b + 1, top + 1;
  fins.face_line.push_back(static_cast<int>(nf) + 1);
  fins.face_line.push_back(static_cast<int>(nf) + 2);
  const std::string e = user_error([&] { check_surface(fins.mesh, recipe, &fins); });
  CHECK_THAT(e, Catch::Contains(fmt::format("is not manifold: 2 edges are shared by more than two faces (the first joins "
                                            "vertices {} and {},", b + 1, b + 2)));
  CHECK_THAT(e, Catch::Contains(fmt::format("grids.obj:{}: note: first face on a non-manifold edge is here", nf + 2)));
}
