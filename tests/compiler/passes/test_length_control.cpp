// Tests of the lengths pass: column stitch bands and the weaving-map definition of a warp's mapped length.
#include <catch2/catch.hpp>

#include "analytic_warps.hpp"
#include "weave/compiler/length_control.hpp"
#include "weave/compiler/surface.hpp"
#include "weave/wcode/weaving_map.hpp"

using namespace weave;
using wcode::Cell;

namespace {
wcode::KnitMap parse(const std::vector<std::string>& top_first) {
  wcode::KnitMap K(static_cast<int>(top_first.size()), static_cast<int>(top_first[0].size()));
  for (std::size_t r = 0; r < top_first.size(); ++r)
    for (std::size_t c = 0; c < top_first[r].size(); ++c)
      K.set(static_cast<int>(top_first.size() - r), static_cast<int>(c) + 1, static_cast<Cell>(top_first[r][c]));
  return K;
}
}  // namespace

TEST_CASE("lengths: a warp counts its column's stitches and Step 3's extension, not gray or floats",
          "[passes][lengths]") {
  // rows bottom to top: "<<<", ">>#", "<<." ; M = 3, warps 1..4
  const auto K = parse({"<<.", ">>#", "<<<"});
  const auto r = compiler::length_control(K, {2, 3, 2, 2}, {0, 2, 4, 6}, 1.0, {});
  REQUIRE(r.warps.size() == 4);
  CHECK(r.warps[0].stitches == 3);  // column 1 stitches in rows 1-3
  CHECK(r.warps[1].stitches == 3);
  CHECK(r.warps[2].stitches == 2);  // row 1 stitch, row 2 held (gray), row 3 Step-3 extension of column 2
  CHECK(r.warps[3].stitches == 1);  // only row 1 ends with a stitch in column 3
  CHECK(r.warps[2].mapped_length_mm == Approx(2.0));
  CHECK(r.column_stitches == std::vector<int>{3, 3, 1});
  CHECK(r.worst_warp == 1);
  CHECK(r.worst_warp_error_mm == Approx(1.0));
  CHECK(r.warnings.empty());
}

TEST_CASE("lengths: a column far outside its warps' band is reported", "[passes][lengths]") {
  const auto K = parse({"<<", ">>", "<<", ">>"});
  const auto r = compiler::length_control(K, {5, 5, 4}, {0, 2, 4}, 1.0, {"x.weave", 3, 5});
  CHECK(r.warnings.empty());  // bands [5, 5] and [4, 5], +-2
  const auto r2 = compiler::length_control(K, {10, 10, 10}, {0, 2, 4}, 1.0, {"x.weave", 3, 5});
  REQUIRE(r2.warnings.size() == 2);
  CHECK(r2.warnings[0].message.find("column 1 has 4 stitches") != std::string::npos);
  CHECK(r2.worst_column_excess == Approx(4.0));
}

TEST_CASE("lengths: band is max(2 stitches, 3 %)", "[passes][lengths]") {
  const auto b = compiler::column_bounds({100, 200, 10}, 2.0);
  REQUIRE(b.size() == 2);
  CHECK(b[0].lo == 50);
  CHECK(b[0].hi == 100);
  CHECK(b[0].slack == Approx(3.0));
  CHECK(b[1].lo == 5);
  CHECK(b[1].slack == Approx(3.0));
  CHECK(compiler::column_bounds({10, 12}, 1.0)[0].slack == 2.0);
}

TEST_CASE("lengths: a surface's warps count what the weaving map from the stitch mesh weaves",
          "[passes][lengths]") {
  compiler::SurfaceJob job;
  job.piece = "dome";
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = 1.0;
  const auto r = compiler::compile_warps(job, test::cap_warps(25.0, test::kPi / 2, 2.0, 1.0));
  const auto woven = wcode::woven_stitches(r.weaving);
  REQUIRE(woven.size() == r.warps.size());
  for (std::size_t j = 0; j < woven.size(); ++j) {
    INFO("warp " << j + 1);
    CHECK(r.warps[j].stitches == woven[j]);
    // The two tip warps are shorter than the one segment pair every warp gets.
    if (r.warps[j].length_mm >= 2.0) CHECK(std::abs(r.warps[j].mapped_length_mm - r.warps[j].length_mm) <= 1.0 + 1e-9);
  }
  CHECK(r.stats.at("warps_within_one_stitch") >= static_cast<double>(r.warps.size()) - 2);
  CHECK(r.stats.at("worst_warp_error_stitches") <= 2.0);
}

TEST_CASE("lengths: a warp off by more than one stitch is a warning naming it", "[passes][lengths]") {
  const auto K = parse({"<<", ">>", "<<", ">>"});
  const std::vector<std::string> places{"", "here", ""};
  const auto r = compiler::length_control(K, {4, 2, 4}, {4, 4, 4}, {-2, 0, 2}, 1.0, {"x.weave", 3, 5}, places);
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].message.find("warp 2 of 3 (+0.0 mm from the source) is woven 2 stitches") != std::string::npos);
  CHECK(r.warnings[0].message.find("(2.0 stitches short): here") != std::string::npos);
  CHECK(r.worst_warp == 2);
  CHECK(r.worst_warp_error_stitches == Approx(2.0));
  CHECK(r.warps_within_one_stitch == 2);
  CHECK(r.warps_20mm == 0);
  // no places: a chart demands nothing, so no per-warp warnings
  CHECK(compiler::length_control(K, {4, 2, 4}, {4, 4, 4}, {-2, 0, 2}, 1.0, {}, {}).warnings.empty());
}

TEST_CASE("lengths: a short float's advice says whether any row order has more rows, and what the cap a row allows",
          "[passes][lengths][floats]") {
  // Warp 2 floats 2 stitches of a 10 mm gap (on the surface it weaves its 4 mm).
  const auto K = parse({"<<", ">>", "<<", ">>"});
  const std::vector<std::string> places{"", "", ""};
  auto warning = [&](int most, compiler::FloatLimit limit) {
    const auto r = compiler::length_control(K, {4, 6, 4}, {4, 4, 4}, {-2, 0, 2}, 1.0, {"x.weave", 3, 5}, places, {},
                                            {0, 10, 0}, {0, 2, 0}, {{}, {2, 10, most}, {}}, limit);
    CHECK(r.floats_short == 1);
    REQUIRE(r.warnings.size() == 1);
    return r.warnings[0].message;
  };
  const std::string forced = warning(2, {});
  CHECK_THAT(forced, Catch::Contains("2 (2.0 of 10.0 mm; 2 rows for 10 releases, at most 2 in any row order)"));
  CHECK_THAT(forced, Catch::Contains("at most 1 stitch height a row: no machine given"));
  CHECK_THAT(forced, Catch::Contains("no row order has more rows there"));
  CHECK_THAT(forced, Catch::Contains("moving the gap"));
  const std::string room = warning(7, {});
  CHECK_THAT(room, Catch::Contains("a row order the stitch mesh allows has more rows there for warp 2 (up to 7 rows)"));
  // Below the W-code's 8 C lines a row, a smaller stitch height raises the cap (the rows and the
  // releases a gap needs scale alike with 1 / s_h, the cap too); at 8 only the gap's place helps.
  const std::string capped = warning(2, {1, 1.5});
  CHECK_THAT(capped, Catch::Contains("at most 1 stitch height a row: the machine's stitch_height_max, 1.5 mm, over s_h, 1 mm"));
  CHECK_THAT(capped, Catch::Contains("a smaller stitch height, or a machine with a larger `stitch_height_max` (the "
                                     "profile's `stitch_height_max_mm`), releases more a row"));
  const std::string most = warning(2, {8, 8.0});
  CHECK_THAT(most, Catch::Contains("8 releases a row is the most the W-code has"));
  CHECK_THAT(most, !Catch::Contains("a smaller stitch height"));
}
