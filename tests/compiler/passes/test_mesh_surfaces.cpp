// End-to-end compile_surface tests: parametric surfaces and the paper's meshes through geom and the passes.
#include <catch2/catch.hpp>

#include <cmath>

#include "data_path.hpp"
#include "map_rules.hpp"
#include "weave/compiler/surface.hpp"
#include "weave/wcode/knit_rules.hpp"

using namespace weave;

namespace {

constexpr double kPi = 3.14159265358979323846;

compiler::SurfaceJob parametric(compiler::SurfaceKind kind, std::map<std::string, double> params, double s_h,
                                double plane_x = 0.0) {
  compiler::SurfaceJob job;
  job.piece = "piece";
  job.surface.kind = kind;
  job.surface.params = std::move(params);
  job.surface.where = {"test.weave", 1, 1};
  job.source.point = {plane_x, 0, 0};
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = s_h;
  return job;
}

compiler::SurfaceJob mesh(const std::string& file, double mm_per_unit, double s_h, bool darts = false) {
  compiler::SurfaceJob job;
  job.piece = "piece";
  job.surface.kind = compiler::SurfaceKind::mesh_file;
  job.surface.path = test::source_path("examples/meshes/" + file);
  job.surface.mm_per_unit = mm_per_unit;
  job.surface.where = {"test.weave", 1, 1};
  job.auto_darts = darts;
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = s_h;
  return job;
}

/// What every compiled surface must keep: the map rules, the column bands, one result per warp.
compiler::SurfaceResult check(const compiler::SurfaceJob& job) {
  auto r = compiler::compile_surface(job);
  INFO("map " << r.map.rows() << " x " << r.map.cols() << ", " << r.warps.size() << " warps");
  CHECK(test::map_problem(r.map).empty());
  CHECK(wcode::check_knit(r.map).ok());
  REQUIRE(static_cast<int>(r.warps.size()) == r.map.cols() + 1);
  // Half-row stitches hold their warps (issue 10): they add weft, not length, so the band counts
  // the other stitches (length control's own count).
  CHECK(r.stats.at("worst_column_excess") <= 0.0);
  return r;
}

}  // namespace

TEST_CASE("surfaces: hemispheres of several radii", "[passes][surfaces]") {
  for (double R : {20.0, 33.0, 46.0}) {
    for (double x0 : {0.0, 1.0}) {
      INFO("R = " << R << ", plane x = " << x0);
      const auto r = check(parametric(compiler::SurfaceKind::hemisphere, {{"radius", R}}, 1.05, x0));
      // the warps at k s_w from the plane whose arcs are not vanishing tips
      // warps at d = k s_w, |d + x0| < pi R / 2 (x0 small against R)
      int expect = 0;
      for (int k = -200; k <= 200; ++k) expect += std::abs(2.0 * k + x0) < kPi * R / 2 ? 1 : 0;
      CHECK(std::abs(static_cast<int>(r.warps.size()) - expect) <= 2);
      CHECK(std::abs(r.map.rows() - kPi * R / 1.05) <= 4);
    }
  }
}

TEST_CASE("surfaces: spherical cap", "[passes][surfaces]") {
  check(parametric(compiler::SurfaceKind::cap, {{"radius", 40.0}, {"angle", 60.0}}, 1.0));
}

TEST_CASE("surfaces: cylinder patch across its rulings has equal columns", "[passes][surfaces]") {
  const auto r = check(parametric(compiler::SurfaceKind::cylinder, {{"radius", 30.0}, {"angle", 120.0}, {"length", 50.0}}, 1.0));
  for (int j = 1; j <= r.map.cols(); ++j) CHECK(std::abs(test::column_stitches(r.map, j) - 50) <= 2);
}

TEST_CASE("surfaces: plate", "[passes][surfaces]") {
  const auto r = check(parametric(compiler::SurfaceKind::plate, {{"width", 40.0}, {"height", 30.0}}, 1.2));
  CHECK(r.warps.size() == 19);  // x = 2k for |x| < 20: the edges x = +-20 are boundary, not warps
  for (int j = 1; j <= r.map.cols(); ++j) CHECK(std::abs(test::column_stitches(r.map, j) - 25) <= 1);
}

TEST_CASE("surfaces: vest front and back with the paper's warp counts", "[passes][surfaces][slow]") {
  for (const auto& [file, scale, s_h, warps] : std::vector<std::tuple<std::string, double, double, int>>{
           {"mannequin_front.obj", 6.5, 1.16, 71}, {"mannequin_back.obj", 6.5, 1.15, 72},
           {"mannequin_front.obj", 13, 1.16, 142}, {"mannequin_back.obj", 13, 1.16, 144}}) {
    INFO(file << " x " << scale);
    const auto r = check(mesh(file, scale, s_h));
    CHECK(std::abs(static_cast<int>(r.warps.size()) - warps) <= 0.03 * warps);
  }
}

// Columns beside the darts fell short of their band at double size until a warp's pieces there were
// ordered by their middles (issue 10); now they must hold.
TEST_CASE("surfaces: triple peak with automatic darts and the paper's warp counts", "[passes][surfaces][slow]") {
  for (const auto& [scale, s_h, warps] : std::vector<std::tuple<double, double, int>>{{6.5, 1.21, 58}, {13.0, 1.31, 116}}) {
    INFO("scale " << scale);
    const auto r = check(mesh("triple_peak.obj", scale, s_h, true));
    CHECK(std::abs(static_cast<int>(r.warps.size()) - warps) <= 0.03 * warps);
  }
}
