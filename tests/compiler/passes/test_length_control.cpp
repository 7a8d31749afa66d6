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

TEST_CASE("lengths: mapped stitches are the weaving map's releases minus the floats outside the piece",
          "[passes][lengths]") {
  compiler::SurfaceJob job;
  job.piece = "dome";
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = 1.0;
  const auto r = compiler::compile_warps(job, test::cap_warps(25.0, test::kPi / 2, 2.0, 1.0));
  const auto& K = r.map;
  const auto W = wcode::build_weaving_map(K);
  for (int j = 1; j <= W.cols(); ++j) {
    int released = 0, floats = 0;
    for (int i = 2; i <= W.rows(); ++i) {
      if (W.at(i, j) == wcode::Weave::blue) continue;  // C = 0: held
      ++released;
      const int k = i - 1;  // the knitting row woven here
      int last = 0;
      for (int c = 1; c <= K.cols(); ++c)
        if (K.at(k, c) != Cell::white) last = c;
      const bool own = j <= K.cols() && wcode::is_stitch(K.at(k, j));
      const bool extension = last == j - 1 && last >= 1 && wcode::is_stitch(K.at(k, last));
      if (!own && !extension) ++floats;  // released outside the piece
    }
    INFO("warp " << j);
    CHECK(r.warps[static_cast<std::size_t>(j) - 1].stitches == released - floats);
  }
}
