// Whole-pipeline tests of weave::geom::warp_curves: closed-form warp lengths, counts, orientation, darts, errors.
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "data_path.hpp"
#include "user_error.hpp"
#include "weave/geom/warp_curves.hpp"

using namespace weave::geom;

using weave::test::user_error;

namespace {

constexpr double pi = 3.14159265358979323846;
const weave::diag::Location recipe{"piece.weave", 3, 11};

SurfaceJob job_for(SurfaceKind kind, std::map<std::string, double> params, double sw = 2.0, double sh = 1.0) {
  SurfaceJob job;
  job.piece = "test";
  job.surface.kind = kind;
  job.surface.params = std::move(params);
  job.surface.where = recipe;
  job.source.kind = SourceKind::plane;
  job.source.normal = {1, 0, 0};
  job.source.point = {0, 0, 0};
  job.stitch_width_mm = sw;
  job.stitch_height_mm = sh;
  return job;
}

SurfaceJob mesh_job(const std::string& name, bool auto_darts = false) {
  SurfaceJob job = job_for(SurfaceKind::mesh_file, {});
  job.surface.path = weave::test::source_path("examples/meshes/" + name);
  job.surface.mm_per_unit = 6.5;
  job.auto_darts = auto_darts;
  return job;
}

// Worst relative warp-length error over warps whose exact length is at least 20 mm.
template <class Exact>
double worst_error(const WarpCurves& w, Exact exact, int* compared = nullptr) {
  double worst = 0;
  int n = 0;
  for (const auto& c : w.curves) {
    double e = exact(c.distance_mm);
    if (e < 20) continue;
    worst = std::max(worst, std::abs(c.length_mm - e) / e);
    ++n;
  }
  if (compared) *compared = n;
  return worst;
}


// The orientation contract: (g x t) . n > 0 on every sampled segment, g and n of the face
// nearest the segment's midpoint (the pass checks the exact face itself; near darts and
// slivers the nearest face can be the wrong one, so a few per mille are tolerated).
double orientation_violations(const WarpCurves& w) {
  Eigen::MatrixXd C(w.F.rows(), 3);
  for (Eigen::Index f = 0; f < w.F.rows(); ++f) C.row(f) = (w.V.row(w.F(f, 0)) + w.V.row(w.F(f, 1)) + w.V.row(w.F(f, 2))) / 3;
  int bad = 0, n_seg = 0;
  for (const auto& c : w.curves)
    for (std::size_t i = 0; i + 1 < c.points.size(); i += 7) {
      if (std::find(c.piece_begin.begin(), c.piece_begin.end(), static_cast<int>(i + 1)) != c.piece_begin.end()) continue;
      Eigen::Vector3d mid = 0.5 * (c.points[i] + c.points[i + 1]), t = c.points[i + 1] - c.points[i];
      Eigen::Index f;
      (C.rowwise() - mid.transpose()).rowwise().squaredNorm().minCoeff(&f);
      Eigen::Vector3d a = w.V.row(w.F(f, 0)), b = w.V.row(w.F(f, 1)), cc = w.V.row(w.F(f, 2));
      Eigen::Vector3d n = (b - a).cross(cc - a);
      Eigen::Vector3d g = w.D[w.F(f, 0)] * n.cross(cc - b) + w.D[w.F(f, 1)] * n.cross(a - cc) + w.D[w.F(f, 2)] * n.cross(b - a);
      if (g.cross(t).dot(n) <= 0) ++bad;
      ++n_seg;
    }
  return static_cast<double>(bad) / n_seg;
}

}  // namespace

TEST_CASE("warp_curves: hemisphere warps have length pi R cos(d/R)", "[geom][analytic]") {
  for (double R : {50.0, 37.0}) {
    INFO("R = " << R);
    auto w = warp_curves(job_for(SurfaceKind::hemisphere, {{"radius", R}}));
    // One warp per 2 mm over the geodesic width pi R (the equator's half-arcs reach pi R / 2).
    const int kmax = static_cast<int>(std::floor(pi * R / 2 / 2.0));
    CHECK(w.curves.size() == static_cast<std::size_t>(2 * kmax + 1));
    CHECK(w.curves.front().k == -kmax);
    int n = 0;
    double err = worst_error(w, [&](double d) { return pi * R * std::cos(d / R); }, &n);
    INFO("worst relative warp length error " << err << " over " << n << " warps");
    CHECK(n > 2 * kmax - 8);
    CHECK(err < 0.002);  // docs/geometry.md: within 0.2 % (measured 0.15 % at R = 50, 0.13 % at R = 37)
    CHECK(orientation_violations(w) < 0.005);
    // Sorted left to right, each one piece, ends on the equator, running from -y to +y.
    for (std::size_t i = 1; i < w.curves.size(); ++i) CHECK(w.curves[i].distance_mm > w.curves[i - 1].distance_mm);
    for (const auto& c : w.curves) {
      CHECK(c.piece_begin.size() == 1);
      CHECK(std::abs(c.points.front().z()) < 1e-6);
      CHECK(std::abs(c.points.back().z()) < 1e-6);
      CHECK(c.points.front().y() < c.points.back().y());
    }
  }
}

TEST_CASE("warp_curves: spherical cap warps are arcs of the circles x = R sin(d/R)", "[geom][analytic]") {
  const double R = 60, alpha = 55 * pi / 180;
  auto w = warp_curves(job_for(SurfaceKind::cap, {{"radius", R}, {"angle", 55}}, 2.0, 1.5));
  auto exact = [&](double d) {
    double r = R * std::cos(d / R), c = R * std::cos(alpha) / r;
    return c >= 1 ? 0.0 : r * (pi - 2 * std::asin(c));
  };
  // The cap's geodesic half-width from x = 0 is R alpha (along the great circle y = 0).
  const int kmax = static_cast<int>(std::floor(R * alpha / 2.0));
  CHECK(w.curves.size() == static_cast<std::size_t>(2 * kmax + 1));
  int n = 0;
  double err = worst_error(w, exact, &n);
  INFO("worst " << err << " over " << n);
  CHECK(n > 2 * kmax - 10);
  CHECK(err < 0.005);
  CHECK(orientation_violations(w) < 0.005);
}

TEST_CASE("warp_curves: cylinder patch with the source along a ruling: every warp is the cylinder's length", "[geom][analytic]") {
  auto w = warp_curves(job_for(SurfaceKind::cylinder, {{"radius", 40}, {"angle", 121}, {"length", 80}}, 2.5, 1.0));
  const int kmax = static_cast<int>(std::floor(40 * 121 * pi / 180 / 2 / 2.5));
  CHECK(w.curves.size() == static_cast<std::size_t>(2 * kmax + 1));
  int n = 0;
  CHECK(worst_error(w, [](double) { return 80.0; }, &n) < 0.001);
  CHECK(n == static_cast<int>(w.curves.size()));
  CHECK(orientation_violations(w) < 0.005);
}

TEST_CASE("warp_curves: flat plate: every warp is the plate's height", "[geom][analytic]") {
  auto w = warp_curves(job_for(SurfaceKind::plate, {{"width", 101}, {"height", 60}}));
  CHECK(w.curves.size() == 51);
  CHECK(worst_error(w, [](double) { return 60.0; }) < 1e-9);
  CHECK(w.curves.front().distance_mm == -50);
  CHECK(orientation_violations(w) < 0.005);
}

TEST_CASE("warp_curves: a boundary on a level is not woven, for OBJ and stdlib plates alike", "[geom][isocurves]") {
  // 60 x 60 mm OBJ plate (3 mm grid, remeshed), source x = 0: its edges x = +-30 lie on the levels k = +-15.
  SurfaceJob obj = job_for(SurfaceKind::mesh_file, {});
  obj.surface.path = weave::test::data_path("geom/plate60.obj");
  obj.surface.mm_per_unit = 1.0;
  SurfaceJob plate = job_for(SurfaceKind::plate, {{"width", 60}, {"height", 60}});
  for (const SurfaceJob* job : {&obj, &plate}) {
    INFO((job == &obj ? "plate60.obj" : "plate(width = 60)"));
    auto w = warp_curves(*job);
    REQUIRE(w.curves.size() == 29);  // d = -28, -26, ..., 28: the edges d = +-30 lie on the boundary
    CHECK(w.curves.front().distance_mm == -28);
    CHECK(w.curves.back().distance_mm == 28);
    for (const auto& c : w.curves) {
      INFO("k = " << c.k);
      CHECK(c.piece_begin.size() == 1);
      CHECK(std::abs(c.length_mm - 60.0) < 1e-3);  // remeshed OBJ: ~1e-4 mm round-off
    }
    for (const auto& d : w.warnings) CHECK_THAT(d.message, !Catch::Contains("dropped"));
    CHECK(orientation_violations(w) < 0.005);
  }
}

TEST_CASE("warp_curves: lengths in messages are rounded", "[geom][messages]") {
  SurfaceJob job = job_for(SurfaceKind::plate, {{"width", 60}, {"height", 40}});
  job.source.point = {100.123456789, 0, 0};
  std::string e = user_error([&] { warp_curves(job); });
  CHECK_THAT(e, Catch::Contains("the surface lies -130.1 mm to -70.1 mm from it along the normal"));
  CHECK_THAT(e, !Catch::Contains("123"));
}

TEST_CASE("warp_curves: a boundary source on a plate gives warps parallel to that edge", "[geom][source]") {
  SurfaceJob job = job_for(SurfaceKind::plate, {{"width", 41}, {"height", 30}});
  job.source.kind = SourceKind::boundary;
  job.source.points = {{-20.5, -15, 0}, {-20.5, 15, 0}};
  auto w = warp_curves(job);
  CHECK(w.curves.size() == 21);  // d = 0, 2, ..., 40
  CHECK(w.curves.front().k == 0);
  CHECK(worst_error(w, [](double) { return 30.0; }) < 1e-9);
}

TEST_CASE("warp_curves: saddle and parametric triple peak (darts = auto) compile", "[geom][darts]") {
  auto s = warp_curves(job_for(SurfaceKind::saddle, {{"width", 60}, {"height", 40}, {"depth", 6}}));
  CHECK(s.curves.size() >= 31);
  CHECK(orientation_violations(s) < 0.005);
  SurfaceJob tp = job_for(SurfaceKind::triple_peak, {{"width", 80}, {"height", 60}, {"peak", 30}});
  std::string e = user_error([&] { warp_curves(tp); });
  CHECK_THAT(e, Catch::StartsWith("piece.weave:3:11: error: the geodesic distance has an interior m"));
  CHECK_THAT(e, Catch::Contains("add `darts = auto`"));
  tp.auto_darts = true;
  auto w = warp_curves(tp);
  CHECK(!w.curves.empty());
  CHECK(orientation_violations(w) < 0.005);
  int notes = 0;
  for (const auto& d : w.warnings) notes += d.message.find("darts = auto: cut a dart") != std::string::npos;
  CHECK(notes >= 2);
}

TEST_CASE("warp_curves: an interior point source gives closed warps, opened by a dart", "[geom][darts]") {
  const double R = 60;
  SurfaceJob job = job_for(SurfaceKind::cap, {{"radius", R}, {"angle", 50}});
  job.source.kind = SourceKind::point;
  job.source.points = {{0, 0, R}};
  std::string e = user_error([&] { warp_curves(job); });
  CHECK_THAT(e, Catch::Contains("interior minimum"));
  DartSpec d;
  d.from = {0, 0, R};
  d.to_boundary = true;
  d.where = {"piece.weave", 5, 3};
  job.darts = {d};
  auto w = warp_curves(job);
  CHECK(w.curves.size() == 26);  // d = 0, 2, ..., 50 < R * 50 deg = 52.4
  // The warp at geodesic radius d is the circle of latitude, opened by the dart: 2 pi R sin(d/R).
  int n = 0;
  CHECK(worst_error(w, [&](double dd) { return 2 * pi * R * std::sin(dd / R); }, &n) < 0.005);
  CHECK(n >= 22);
  CHECK(orientation_violations(w) < 0.005);
}

TEST_CASE("warp_curves: the shared vest meshes give the paper's warp counts", "[geom][shared]") {
  // Table 1: Vest-Front 71 warps, Vest-Back 72 at 2 mm (about 6.5 mm per mesh unit).
  auto front = warp_curves(mesh_job("mannequin_front.obj"));
  auto back = warp_curves(mesh_job("mannequin_back.obj"));
  CHECK(std::abs(static_cast<int>(front.curves.size()) - 71) <= 2);
  CHECK(std::abs(static_cast<int>(back.curves.size()) - 72) <= 2);
  CHECK(orientation_violations(front) < 0.005);
  CHECK(orientation_violations(back) < 0.005);
  // The armholes split the outer warps into pieces that follow each other.
  int split = 0;
  for (const auto& c : front.curves) split += c.piece_begin.size() > 1;
  CHECK(split > 0);
  CHECK(front.D.allFinite());
}

TEST_CASE("warp_curves: the shared triple peak needs darts = auto and then compiles", "[geom][shared][darts]") {
  std::string e = user_error([] { warp_curves(mesh_job("triple_peak.obj")); });
  CHECK_THAT(e, Catch::Contains("interior maximum") && Catch::Contains("darts = auto"));
  auto w = warp_curves(mesh_job("triple_peak.obj", true));
  CHECK(std::abs(static_cast<int>(w.curves.size()) - 58) <= 2);  // Table 1: 58 warps
  CHECK(orientation_violations(w) < 0.005);
}

TEST_CASE("warp_curves: debug files: field PLY and isocurve OBJ", "[geom][debug]") {
  SurfaceJob job = job_for(SurfaceKind::plate, {{"width", 21}, {"height", 10}});
  auto dir = std::filesystem::temp_directory_path() / ("weave_geom_debug_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  job.debug_dir = dir.string();
  job.dump_after = "source";
  auto w = warp_curves(job);
  std::ifstream ply(dir / "test.field.ply"), obj(dir / "test.isocurves.obj");
  REQUIRE(ply);
  REQUIRE(obj);
  std::string line;
  std::getline(ply, line);
  CHECK(line == "ply");
  int l_lines = 0;
  while (std::getline(obj, line)) l_lines += line.rfind("l ", 0) == 0;
  CHECK(l_lines == static_cast<int>(w.curves.size()));
  CHECK(std::filesystem::exists(dir / "test.source.ply"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("warp_curves: a polyline source along the great circle x = 0 gives the plane's warps", "[geom][source]") {
  const double R = 40;
  SurfaceJob plane = job_for(SurfaceKind::hemisphere, {{"radius", R}});
  SurfaceJob line = plane;
  line.source.kind = SourceKind::polyline;
  // From -y to +y over the pole: +x is on the right, as for plane(normal = [1, 0, 0]).
  line.source.points = {{0, -R, 0}, {0, -R * 0.7071, R * 0.7071}, {0, 0, R}, {0, R * 0.7071, R * 0.7071}, {0, R, 0}};
  auto wp = warp_curves(plane);
  auto wl = warp_curves(line);
  REQUIRE(wl.curves.size() == wp.curves.size());
  for (std::size_t i = 0; i < wp.curves.size(); ++i) {
    CHECK(wl.curves[i].k == wp.curves[i].k);
    if (wp.curves[i].length_mm >= 20) CHECK(wl.curves[i].length_mm == Approx(wp.curves[i].length_mm).epsilon(0.005));
  }
  CHECK(worst_error(wl, [&](double d) { return pi * R * std::cos(d / R); }) < 0.005);
}

TEST_CASE("warp_curves: an annulus is refused, and compiles once a dart joins its two boundaries", "[geom][darts]") {
  SurfaceJob job = job_for(SurfaceKind::mesh_file, {});
  job.surface.path = weave::test::data_path("geom/annulus.obj");
  job.surface.mm_per_unit = 20;  // a 60 mm square ring around a 20 mm hole: remeshed to 1 mm
  job.source.point = {30, 0, 0};
  CHECK_THAT(user_error([&] { warp_curves(job); }), Catch::Contains("2 boundary loops"));
  DartSpec d;
  d.from = {20, 20, 0};  // inner corner
  d.to = {0, 0, 0};      // outer corner
  d.to_boundary = false;
  job.darts = {d};
  job.auto_darts = true;  // the hole's shadow has a ridge with an interior maximum beside the hole
  auto w = warp_curves(job);
  CHECK(w.curves.size() >= 31);  // x = 0 .. 60 in 2 mm steps, more where paths go around the hole
  bool remeshed = false;
  for (const auto& n : w.warnings) remeshed |= n.message.find("surface remeshed") != std::string::npos;
  CHECK(remeshed);
  // The warp at x = 30 crosses the ring twice around the hole: 2 x 20 mm of woven length.
  for (const auto& c : w.curves)
    if (c.k == 0) CHECK(c.length_mm == Approx(40).epsilon(0.01));
}

TEST_CASE("warp_curves: prepare_surface's task beside the check gets the prepared mesh, and only that", "[geom][source]") {
  int calls = 0;
  Mesh seen;
  const auto task = [&](const Mesh& m) { ++calls, seen = m; };
  // The vest back: neither remeshed nor darted, so the mesh checked is the one prepared.
  const SurfaceJob vest = mesh_job("mannequin_back.obj");
  const PreparedSurface p = prepare_surface(vest, task);
  CHECK(calls == 1);
  CHECK(seen.V == p.mesh.V);
  CHECK(seen.F == p.mesh.F);
  CHECK(p.mesh.F == prepare_surface(vest).mesh.F);
  // A 3 mm grid against a 2 mm stitch width is remeshed after the check: no task, the same surface.
  calls = 0;
  SurfaceJob plate = job_for(SurfaceKind::mesh_file, {});
  plate.surface.path = weave::test::data_path("geom/plate60.obj");
  plate.surface.mm_per_unit = 1.0;
  const PreparedSurface remeshed = prepare_surface(plate, task);
  CHECK(calls == 0);
  CHECK(remeshed.mesh.F == prepare_surface(plate).mesh.F);
  // Explicit darts change the mesh after the check: no task.
  SurfaceJob darted = vest;
  DartSpec d;
  d.from = {0, 0, 0};
  d.to_boundary = true;
  darted.darts = {d};
  CHECK(user_error([&] { prepare_surface(darted, task); }) == user_error([&] { prepare_surface(darted); }));
  CHECK(calls == 0);
  // A bad surface (1 mm edges: no remesh) is the check's own error, raised after the task ran.
  SurfaceJob bad = job_for(SurfaceKind::mesh_file, {});
  bad.surface.path = weave::test::data_path("geom/nonmanifold_edge.obj");
  bad.surface.mm_per_unit = 1.0;
  const std::string alone = user_error([&] { prepare_surface(bad); });
  CHECK_THAT(alone, Catch::Contains("is not manifold"));
  CHECK(user_error([&] { prepare_surface(bad, task); }) == alone);
  CHECK(calls == 1);
  // A task that throws (it reads the mesh before the check has passed it) does not hide the check's
  // error, nor cancel the check: before, the task's throw won and a bad surface was an internal error.
  const auto throws = [](const Mesh&) { throw std::runtime_error("the task failed"); };
  CHECK(user_error([&] { prepare_surface(bad, throws); }) == alone);
  // On a good surface the task's error is the call's.
  CHECK_THROWS_WITH(prepare_surface(vest, throws), "the task failed");
}
