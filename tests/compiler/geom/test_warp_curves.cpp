// Whole-pipeline tests of weave::geom::warp_curves on analytic surfaces with closed-form warp lengths.
#include <cmath>

#include <catch2/catch.hpp>

#include "weave/geom/warp_curves.hpp"

using namespace weave::geom;

namespace {

constexpr double pi = 3.14159265358979323846;

SurfaceJob job_for(SurfaceKind kind, std::map<std::string, double> params, double sw = 2.0, double sh = 1.0) {
  SurfaceJob job;
  job.piece = "test";
  job.surface.kind = kind;
  job.surface.params = std::move(params);
  job.surface.where = {"test.weave", 3, 11};
  job.source.kind = SourceKind::plane;
  job.source.normal = {1, 0, 0};
  job.source.point = {0, 0, 0};
  job.stitch_width_mm = sw;
  job.stitch_height_mm = sh;
  job.max_warps = 1000;
  return job;
}

// Worst relative warp-length error over warps of at least 20 mm.
template <class Exact>
double worst_error(const WarpCurves& w, Exact exact) {
  double worst = 0;
  for (const auto& c : w.curves) {
    double e = exact(c.distance_mm);
    if (e < 20) continue;
    worst = std::max(worst, std::abs(c.length_mm - e) / e);
  }
  return worst;
}

}  // namespace

TEST_CASE("warp_curves: hemisphere warps have length pi R cos(d/R)", "[geom][analytic]") {
  const double R = 50;
  auto w = warp_curves(job_for(SurfaceKind::hemisphere, {{"radius", R}}));
  // Warps at k * 2 mm for |k * 2| <= pi R / 2 (the distance from x = 0 reaches pi R / 2 at the equator's ends).
  const int kmax = static_cast<int>(std::floor(pi * R / 2 / 2.0));
  CHECK(w.curves.size() == static_cast<std::size_t>(2 * kmax + 1) );
  double err = worst_error(w, [&](double d) { return pi * R * std::cos(d / R); });
  INFO("worst relative warp length error " << err);
  CHECK(err < 0.005);
}
