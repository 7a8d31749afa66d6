// Warp fidelity over the machine profile's whole stitch height range, not only the examples' heights.
#include <catch2/catch.hpp>

#include <cmath>

#include "../passes/analytic_warps.hpp"
#include "weave/compiler/surface.hpp"
#include "weave/hal/profile.hpp"

using namespace weave;

TEST_CASE("fidelity: at every stitch height the profile allows, >= 97 % of warps of >= 20 mm within one stitch, "
          "none beyond three",
          "[pipeline][fidelity]") {
  const hal::Profile machine = hal::Profile::prototype();
  const double lo = machine.stitch_height_min_mm, hi = machine.stitch_height_max_mm;
  struct Surface {
    const char* what;
    std::vector<compiler::WarpPolyline> warps;
  };
  const std::vector<Surface> surfaces{{"hemisphere R 30, source off centre", test::cap_warps(30.0, test::kPi / 2, 2.0, 1.0)},
                                      {"cap R 50, 55 deg", test::cap_warps(50.0, 55 * test::kPi / 180, 2.0)},
                                      {"cylinder r 30", test::cylinder_warps(30.0, 2.0, 80.0, 2.0)}};
  // The range's ends, a geometric middle and an odd height between.
  for (const double s_h : {lo, std::sqrt(lo * hi), 1.37, hi})
    for (const auto& s : surfaces) {
      INFO(s.what << " at s_h = " << s_h << " mm");
      compiler::SurfaceJob job;
      job.piece = "p";
      job.stitch_width_mm = 2.0;
      job.stitch_height_mm = s_h;
      const auto res = compiler::compile_warps(job, s.warps);
      int long_warps = 0, within = 0;
      for (const auto& w : res.warps) {
        if (w.length_mm < 20) continue;
        const double err = std::abs((w.stitches - w.float_stitches) * s_h - w.length_mm) / s_h;
        INFO("warp " << w.index << ": " << err << " stitches off");
        CHECK(err <= 3 + 1e-9);
        ++long_warps;
        within += err <= 1 + 1e-9;
      }
      REQUIRE(long_warps > 0);
      CHECK(within >= 0.97 * long_warps);
    }
}
