// source = auto (issue 16): the choice on the paper's meshes in a turned frame, darts, determinism, report data.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <tuple>

#include <Eigen/Geometry>
#include <tbb/global_control.h>

#include "data_path.hpp"
#include "turned_obj.hpp"
#include "weave/compiler/surface.hpp"
#include "weave/geom/choose_source.hpp"
#include "weave/geom/parametric_surface.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/map_image.hpp"

using namespace weave;

namespace {

compiler::SurfaceJob mesh_job(const std::string& path, double s_h, bool darts) {
  compiler::SurfaceJob job;
  job.piece = "piece";
  job.surface.kind = compiler::SurfaceKind::mesh_file;
  job.surface.path = path;
  job.surface.mm_per_unit = 6.5;
  job.surface.where = {"test.weave", 1, 1};
  job.source.kind = compiler::SourceKind::automatic;
  job.source.where = {"test.weave", 2, 13};
  job.auto_darts = darts;
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = s_h;
  job.source.bounds.warps = 100;
  return job;
}

/// The OBJ turned by R about the origin, in the temporary folder.
std::string turned(const std::string& file, const Eigen::Matrix3d& R) {
  return test::turned_obj(test::source_path("examples/meshes/" + file), R,
                          (std::filesystem::temp_directory_path() / ("weave_turned_" + std::to_string(::getpid()) + "_" + file)).string());
}

double plane_angle_deg(const geom::Point3& n, const Eigen::Vector3d& m) {
  const Eigen::Vector3d a(n[0], n[1], n[2]);
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(m.normalized())))) * 180 / 3.14159265358979323846;
}

/// A flat plate of width x height mm with source = auto at the prototype's pitch (100 warps).
compiler::SurfaceJob plate_job(double width, double height) {
  compiler::SurfaceJob job;
  job.piece = "plate";
  job.surface.kind = compiler::SurfaceKind::plate;
  job.surface.params = {{"width", width}, {"height", height}};
  job.source.kind = compiler::SourceKind::automatic;
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = 1.0;
  job.source.bounds.warps = 100;
  return job;
}

// compile_surface(job) refuses the job: a UserError whose diagnostics name `location` and say `message`.
void require_user_error(const compiler::SurfaceJob& job, const std::string& location, const std::string& message) {
  try {
    compiler::compile_surface(job);
    FAIL("expected an error");
  } catch (const diag::UserError& e) {
    const std::string msg = e.diagnostics().str();
    CHECK(msg.find(location) != std::string::npos);
    CHECK(msg.find(message) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("auto source: a turned vest gets a plane within 20 degrees of the paper's x = 0", "[source][auto]") {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.9, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  for (const char* file : {"mannequin_front.obj", "mannequin_back.obj"}) {
    INFO(file);
    const compiler::SurfaceJob job = mesh_job(turned(file, R), 1.15, false);
    const compiler::SurfaceResult r = compiler::compile_surface(job);
    REQUIRE(r.choice);
    REQUIRE(r.source.kind == geom::SourceKind::plane);
    CHECK(plane_angle_deg(r.source.normal, R * Eigen::Vector3d(1, 0, 0)) < 20);
    CHECK(r.warps.size() <= 100);
    CHECK(r.choice->mirror);
    CHECK(r.choice->chosen.score.exact);
    CHECK(r.choice->chosen.score.fits);
    CHECK(r.choice->best.size() == 5);
    CHECK(r.choice->best.front().score.total == Approx(r.choice->chosen.score.total));
    CHECK(r.choice->recipe.rfind("plane(normal = [", 0) == 0);
    CHECK(r.stats.count("stitch_distortion"));
    // The compile-time note names the choice and the text that pins it.
    REQUIRE(!r.warnings.empty());
    CHECK(r.warnings.front().message.find("source = auto chose " + r.choice->recipe) == 0);
    CHECK(r.warnings.front().message.find("pin it with `source = " + r.choice->recipe + "`") != std::string::npos);
    // Deterministic: the same input gives the same choice.
    const compiler::SurfaceResult again = compiler::compile_surface(job);
    CHECK(again.choice->recipe == r.choice->recipe);
  }
}

TEST_CASE("auto source: the benchmark's meshes get the planes chosen before the screening's speed-ups", "[source][auto]") {
  // The choices `weave_bench_source` recorded on 2026-12-24 before issue 23's levers (those levers
  // must not move a plane). Since the coarse-to-fine screening (stop 31) every candidate is screened
  // first on a rough copy and only the best again on the coarse mesh, whose scores are the same to the
  // last bits. At most two finalists: the vest front's mirror plane alone; on the triple peak the best
  // screened stops after its dart round (two darts, 8 points, above y = 0's exact 6.40).
  struct Row {
    const char* file;
    double s_h;
    bool darts;
    const char* recipe;
    int coarse_faces;
    double screened_best;  ///< the screening's best total, to the last bits: the same coarse mesh, levels and mirror partners
    int finished;          ///< finalists: the best, then the axis plane near it, the mirror plane, the unseparated
    int stopped;           ///< finalists stopped after a dart round (they could not win)
    const char* loser;     ///< the other finalist finished (empty: none)
  };
  const Row rows[] = {
      {"mannequin_front.obj", 1.15, false, "plane(normal = [0.9999, -0.003, 0.016], point = [-0.18, 9.51, 25.52] mm)", 2000, 2.289750373172338, 1, 0, ""},
      // turns8 (2026-12-25): the finalists' full compiles price sheared rungs (link_strips), so their
      // scores moved and the mirror plane wins (before: normal = [0.9962, 0.0866, 0.0118], the best
      // screened). auto9: the mirror plane, within 10 % of the best screened, finishes alone.
      {"mannequin_back.obj", 1.15, false, "plane(normal = [0.9999, -0.0006, 0.0119], point = [-0.14, 12.91, -21.32] mm)", 1999, 2.7527093795428463, 1, 0, ""},
      {"triple_peak.obj", 1.24, true, "plane(normal = [0, 1, 0], point = [0, 0, 9.98] mm)", 2000, 5.244466861892791, 1, 1, ""},
  };
  for (const Row& row : rows) {
    INFO(row.file);
    const compiler::SurfaceResult r = compiler::compile_surface(mesh_job(test::source_path(std::string("examples/meshes/") + row.file), row.s_h, row.darts));
    REQUIRE(r.choice);
    CHECK(r.choice->recipe == row.recipe);
    CHECK(r.choice->coarse_faces == row.coarse_faces);
    CHECK(r.choice->rough_faces > 0);
    CHECK(r.choice->rough_faces < r.choice->coarse_faces / 3);
    CHECK(r.choice->fine < r.choice->candidates / 3);
    REQUIRE(!r.choice->screened.empty());
    CHECK(r.choice->screened.front().score.total == Approx(row.screened_best).epsilon(1e-12));
    CHECK(!r.choice->screened.front().score.rough);
    CHECK(r.choice->screened.back().score.rough);
    CHECK(r.choice->finished == row.finished);
    CHECK(r.choice->stopped == row.stopped);
    REQUIRE(r.choice->best.size() >= 2);
    CHECK(r.choice->best[0].score.exact);
    CHECK(geom::recipe_text(r.choice->best[0].spec) == row.recipe);
    CHECK(r.choice->best[1].score.exact == (row.finished == 2));
    if (row.finished == 2) CHECK(geom::recipe_text(r.choice->best[1].spec) == row.loser);
    // The finalists draw no lengths plot; the chosen one's is drawn afterwards, the plot of its pinned compile.
    if (std::string(row.file) == "mannequin_back.obj") {
      compiler::SurfaceJob pinned = mesh_job(test::source_path(std::string("examples/meshes/") + row.file), row.s_h, row.darts);
      pinned.source = r.choice->chosen.spec;
      const compiler::SurfaceResult p = compiler::compile_surface(pinned);
      CHECK(!r.lengths_png.empty());
      CHECK(r.lengths_png == p.lengths_png);
    }
  }
}

TEST_CASE("auto source: the benchmark's turned vests get the planes chosen before the screening's speed-ups", "[source][auto]") {
  // bench/choose_source.cpp's three fixed rotations of each vest, and the planes main chose with every
  // finalist finished (bench/choose_source.cpp's rotated frames, main at 4a22636 after turns8's squarer
  // turns, whose scores made the back's second rotation choose its mirror plane, 0.7 deg off the paper's,
  // instead of [0.2764, 0.3605, 0.8909], 11.4 deg off): one is the mirror plane, which is not the best
  // screened (the first rotation of the back), two are stage 2's turns of hemisphere samples.
  const char* expected[2][3] = {
      {"plane(normal = [0.8144, 0.5335, -0.2285], point = [5.7, 3.01, 26.46] mm)",
       "plane(normal = [0.3319, 0.1576, 0.93], point = [-15.5, -20.41, 9.21] mm)",
       "plane(normal = [0.7692, -0.6342, 0.0782], point = [7.43, 12.19, 23.19] mm)"},
      {"plane(normal = [0.8118, 0.5362, -0.2313], point = [-14.19, 14.47, -14.52] mm)",
       "plane(normal = [0.3309, 0.1623, 0.9296], point = [-6, 24.06, -2.5] mm)",
       "plane(normal = [0.7933, -0.6021, 0.0906], point = [-15.14, -19.56, -3.03] mm)"},
  };
  const char* files[2] = {"mannequin_front.obj", "mannequin_back.obj"};
  for (int f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) {
      INFO(files[f] << " rotation " << k);
      const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(1.3 * k + 0.4), std::cos(2.1 * k + 1.1), 0.7 + 0.2 * k).normalized();
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7 + 0.9 * k, axis).toRotationMatrix();
      const compiler::SurfaceResult r = compiler::compile_surface(mesh_job(turned(files[f], R), 1.15, false));
      REQUIRE(r.choice);
      CHECK(r.choice->recipe == expected[f][k]);
      CHECK(r.choice->finished <= 2);
    }
}

TEST_CASE("auto source: the triple peak needs no more darts than the paper's plane x = 0", "[source][auto]") {
  compiler::SurfaceJob job = mesh_job(test::source_path("examples/meshes/triple_peak.obj"), 1.24, true);
  const compiler::SurfaceResult chosen = compiler::compile_surface(job);
  job.source.kind = compiler::SourceKind::plane;
  job.source.normal = {1, 0, 0};
  job.source.point = {0, 0, 0};
  const compiler::SurfaceResult paper = compiler::compile_surface(job);
  CHECK(!paper.choice);
  REQUIRE(paper.darts.size() == 2);  // the report's `darts` for a given source too
  for (const auto& d : paper.darts) {
    CHECK(d.automatic);
    CHECK(d.length_mm > 0);
    CHECK(d.length_mm >= (d.to - d.from).norm() - 1e-9);
  }
  int auto_darts = 0;
  for (const auto& d : chosen.darts) auto_darts += d.automatic;
  CHECK(auto_darts <= 2);
  CHECK(chosen.choice->chosen.score.darts == auto_darts);
}

TEST_CASE("auto source: auto(points) and auto(boundary) choose only from their family", "[source][auto]") {
  compiler::SurfaceJob job;
  job.piece = "dome";
  job.surface.kind = compiler::SurfaceKind::hemisphere;
  job.surface.params = {{"radius", 30}};
  job.source.kind = compiler::SourceKind::automatic;
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = 1.0;
  job.source.bounds.warps = 100;
  job.source.families = geom::family_points;
  auto r = compiler::compile_surface(job);
  CHECK(r.source.kind == geom::SourceKind::point);
  for (const auto& c : r.choice->best) CHECK(c.family == "points");
  job.source.families = geom::family_boundary;
  job.auto_darts = true;  // a boundary arc's field on the dome has low interior maxima near the rim
  r = compiler::compile_surface(job);
  CHECK(r.source.kind == geom::SourceKind::boundary);
  // No candidate fits a machine too narrow for the dome: a located error that says what to do.
  job.source.families = geom::family_all;
  job.auto_darts = false;
  job.source.bounds.warps = 5;
  job.source.where = {"dome.weave", 4, 13};
  require_user_error(job, "dome.weave:4:13", "source = auto: no candidate source makes a weavable piece");
}

TEST_CASE("auto source: a flat plate's own plane is no mirror plane, an axis plane in it is", "[source][auto]") {
  // The plane that holds a flat surface maps every vertex onto itself (RMS 0): taken as the mirror, it
  // counted every field's D(v) + D(v) as asymmetry (about 0.44 for every candidate), and auto chose a
  // tilted plane (35 warps, stitch distortion 0.12 on this plate) over the axis planes (no distortion).
  const compiler::SurfaceJob job = plate_job(60, 40);
  const compiler::SurfaceResult r = compiler::compile_surface(job);
  REQUIRE(r.choice);
  REQUIRE(r.choice->mirror);
  CHECK(std::abs(r.choice->mirror->normal.z()) < 1e-6);  // a mirror across the plate, not the plate's own plane
  CHECK(r.choice->recipe == "plane(normal = [0, 1, 0], point = [0, 0, 0] mm)");
  CHECK(r.choice->chosen.score.asymmetry < 1e-6);
  CHECK(r.choice->chosen.score.distortion < 0.01);
  // The mirror search alone: a flat mesh's normal is refused, a mirror across it is kept.
  const std::optional<geom::MirrorPlane> mp = geom::find_mirror_plane(geom::parametric_surface(job.surface, 1.0));
  REQUIRE(mp);
  CHECK(std::abs(mp->normal.z()) < 1e-6);
}

TEST_CASE("auto source: when nothing fits, the fewest warps come from the screening mesh, not its rough copy", "[source][auto]") {
  // A 300 x 300 mm plate needs 151 warps across in every direction (s_w 2 mm); a boundary arc screened
  // only on the rough copy counted 150, and the error named that.
  compiler::SurfaceJob job = plate_job(300, 300);
  job.source.where = {"plate.weave", 4, 12};
  require_user_error(job, "plate.weave:4:12",
                     "every candidate needs at least 151 warps across, in every direction, and the machine has 100");
}

TEST_CASE("auto source: a surface of at most 1000 faces is screened without a rough copy", "[source][auto]") {
  const compiler::SurfaceJob job = plate_job(24, 14);
  const compiler::SurfaceResult r = compiler::compile_surface(job);
  REQUIRE(r.choice);
  REQUIRE(r.choice->coarse_faces <= 1000);
  CHECK(r.choice->rough_faces == 0);  // the report's `rough_faces`: 0, none
  CHECK(r.choice->fine == static_cast<int>(r.choice->screened.size()));
  for (const auto& c : r.choice->screened) CHECK(!c.score.rough);
  CHECK(r.choice->finished >= 1);
}

TEST_CASE("auto source: a leading mirror plane that does not fit once exact gives way to the other finalists", "[source][auto]") {
  // The vest back on a machine of 71 warps: the mirror plane screens 72 warps (within the screening's
  // 3 % slack), leads and finishes alone with 72, more than the machine's; the finalists it went
  // without (the best screened's queue, less the mirror plane) are finished then. None fits either
  // (72 warps or more): the compile pipeline's fit hook refuses the piece.
  compiler::SurfaceJob job = mesh_job(test::source_path("examples/meshes/mannequin_back.obj"), 1.15, false);
  job.source.bounds.warps = 71;
  const compiler::SurfaceResult r = compiler::compile_surface(job);
  REQUIRE(r.choice);
  REQUIRE(r.choice->mirror);
  CHECK(r.choice->finished >= 2);
  REQUIRE(r.choice->best.size() >= 2);
  for (int i = 0; i < 2; ++i) {
    INFO(geom::recipe_text(r.choice->best[i].spec));
    CHECK(r.choice->best[i].score.exact);
    CHECK(!r.choice->best[i].score.fits);
    CHECK(r.choice->best[i].score.warps > 71);
  }
  CHECK(plane_angle_deg(r.choice->best[0].spec.normal, r.choice->mirror->normal) < 0.1);  // the mirror plane, the best exact total
  CHECK(plane_angle_deg(r.choice->best[1].spec.normal, r.choice->mirror->normal) > 2.6);
}

TEST_CASE("auto source: one core or two make the same choice, scores and map", "[source][auto]") {
  // Made beside other work on two cores: the screening mesh beside the surface's checks, the mirror
  // partners beside the finalists, the screenings of independent candidates; on one core each waits
  // its turn. The vest back (a mirror plane, partners read by the finalist) and the triple peak (darts).
  for (const auto& [file, s_h, darts] : {std::tuple{"mannequin_back.obj", 1.15, false}, std::tuple{"triple_peak.obj", 1.24, true}}) {
    INFO(file);
    const compiler::SurfaceJob job = mesh_job(test::source_path(std::string("examples/meshes/") + file), s_h, darts);
    const compiler::SurfaceResult two = compiler::compile_surface(job);
    const compiler::SurfaceResult one = [&] {
      const tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
      return compiler::compile_surface(job);
    }();
    REQUIRE(one.choice);
    REQUIRE(two.choice);
    CHECK(one.choice->recipe == two.choice->recipe);
    CHECK(one.choice->finished == two.choice->finished);
    CHECK(one.choice->stopped == two.choice->stopped);
    CHECK(one.choice->chosen.score.total == two.choice->chosen.score.total);
    CHECK(one.choice->chosen.score.asymmetry == two.choice->chosen.score.asymmetry);
    REQUIRE(one.choice->screened.size() == two.choice->screened.size());
    for (std::size_t i = 0; i < one.choice->screened.size(); ++i) {
      INFO("rank " << i + 1);
      CHECK(geom::recipe_text(one.choice->screened[i].spec) == geom::recipe_text(two.choice->screened[i].spec));
      CHECK(one.choice->screened[i].score.total == two.choice->screened[i].score.total);
    }
    CHECK(wcode::write_knit(one.map) == wcode::write_knit(two.map));
    CHECK(wcode::weaving_map_png(one.weaving) == wcode::weaving_map_png(two.weaving));
    CHECK(one.lengths_png == two.lengths_png);
    CHECK(one.stats == two.stats);
  }
}
