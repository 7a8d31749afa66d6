// Tests of the knitmap pass (row tracing, ordering, rule-4 repair) and of its rule check.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "analytic_warps.hpp"
#include "map_rules.hpp"
#include "weave/compiler/build_knit_map.hpp"

using namespace weave;
using wcode::Cell;

namespace {

compiler::StitchMesh mesh_of(const std::vector<compiler::WarpPolyline>& ws) {
  compiler::LinkOptions o;
  o.stitch_width_mm = 2.0;
  o.stitch_height_mm = 1.0;
  return compiler::link_strips(compiler::sample_warps(ws, 1.0), o);
}

std::vector<std::pair<double, double>> loose(int M) { return std::vector<std::pair<double, double>>(static_cast<std::size_t>(M), {0.0, 1e9}); }

}  // namespace

TEST_CASE("knitmap: a rectangle is full rows alternating from the bottom", "[passes][knitmap]") {
  const auto mesh = mesh_of(test::plate_warps(8.0, 2.0, [](double) { return 0.0; }, [](double) { return 10.0; }));
  const auto b = compiler::build_knit_map(mesh, loose(4));
  REQUIRE(b.map.rows() == 10);
  REQUIRE(b.map.cols() == 4);
  for (int i = 1; i <= 10; ++i)
    for (int j = 1; j <= 4; ++j) CHECK(b.map.at(i, j) == (i % 2 ? Cell::ltr : Cell::rtl));
  CHECK(b.repaired_turns == 0);
  for (int r : b.face_row) CHECK(r > 0);
}

TEST_CASE("knitmap: short rows of a wedge become gray cells, rows meet end to end", "[passes][knitmap]") {
  // a quarter sphere: columns get shorter to the right, turns on the right side only
  auto ws = test::cap_warps(30.0, test::kPi / 2, 2.0);
  ws.erase(ws.begin(), ws.begin() + static_cast<long>(ws.size() / 2));
  const auto mesh = mesh_of(ws);
  const auto b = compiler::build_knit_map(mesh, loose(mesh.columns_count()));
  CHECK(test::map_problem(b.map).empty());
  CHECK(b.map.rows() >= 94);  // pi * 30 / 1.0 stitches in the first column
  int gray = 0;
  for (int i = 1; i <= b.map.rows(); ++i)
    for (int j = 1; j <= b.map.cols(); ++j) gray += b.map.at(i, j) == Cell::gray;
  CHECK(gray > 0);
  // every mesh face is a stitch of the map, at its own column
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (b.face_row[f] == 0) continue;
    CHECK(wcode::is_stitch(b.map.at(b.face_row[f], mesh.faces[f].column + 1)));
  }
}

TEST_CASE("knitmap: stitch bookkeeping adds up per column", "[passes][knitmap]") {
  const auto mesh = mesh_of(test::cap_warps(30.0, test::kPi / 2, 2.0, 3.0));
  const auto b = compiler::build_knit_map(mesh, loose(mesh.columns_count()));
  CHECK(test::map_problem(b.map).empty());
  std::vector<int> expect(static_cast<std::size_t>(mesh.columns_count()), 0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (b.face_row[f] > 0) ++expect[static_cast<std::size_t>(mesh.faces[f].column)];
  for (const auto& a : b.added) ++expect[static_cast<std::size_t>(a.col) - 1];
  for (int j = 1; j <= mesh.columns_count(); ++j) CHECK(test::column_stitches(b.map, j) == expect[static_cast<std::size_t>(j) - 1]);
  int dropped = 0;
  for (int r : b.face_row) dropped += r == 0;
  CHECK(dropped == b.dropped_stitches);
}

TEST_CASE("knitmap: the most rows any order puts between two rows are those below neither nor above",
          "[passes][knitmap][floats]") {
  // By hand: 1 below 2 and 3, 2 below 4, 3 below 5, 4 and 5 below 6. Between 2 and 4 any order
  // can put 3 and 5 (neither is below 2 or above 4), though this order has none there.
  compiler::KnitMapBuild hand;
  hand.rows_above = {{2, 3}, {4}, {5}, {6}, {6}, {}};
  CHECK(compiler::rows_between_at_most(hand, 2, 4) == 2);
  CHECK(compiler::rows_between_at_most(hand, 1, 6) == 4);
  CHECK(compiler::rows_between_at_most(hand, 4, 5) == 1);  // 3: below 5, but not below 4
  CHECK(compiler::rows_between_at_most(hand, 3, 4) == 2);  // 2 and 5

  // A plate 10 mm high with two peaks of 8 mm more on its top edge, against the relation taken
  // from the faces themselves and closed transitively (Warshall), for every pair of rows.
  const auto peak = [](double x, double at) { return 8.0 * std::max(0.0, 1.0 - std::abs(x - at) / 5.0); };
  const auto mesh = mesh_of(test::plate_warps(
      36.0, 2.0, [](double) { return 0.0; }, [&](double x) { return 10.0 + peak(x, 6.0) + peak(x, 30.0); }));
  const auto b = compiler::build_knit_map(mesh, loose(mesh.columns_count()));
  REQUIRE(b.dropped_stitches == 0);
  const int N = b.map.rows();
  REQUIRE(static_cast<int>(b.rows_above.size()) == N);
  std::vector<std::vector<char>> below(static_cast<std::size_t>(N), std::vector<char>(static_cast<std::size_t>(N), 0));
  for (const auto& col : mesh.columns)
    for (std::size_t k = 1; k < col.size(); ++k) {
      const int lo = b.face_row[static_cast<std::size_t>(col[k - 1])], hi = b.face_row[static_cast<std::size_t>(col[k])];
      REQUIRE(lo < hi);  // the map's order keeps the columns' order
      below[static_cast<std::size_t>(lo - 1)][static_cast<std::size_t>(hi - 1)] = 1;
    }
  for (int r = 0; r < N; ++r)
    for (int s : b.rows_above[static_cast<std::size_t>(r)]) CHECK(below[static_cast<std::size_t>(r)][static_cast<std::size_t>(s - 1)]);
  for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k)
    for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i)
      if (below[i][k])
        for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) below[i][j] = below[i][j] || below[k][j];
  for (int a = 1; a <= N; ++a)
    for (int c = a + 1; c <= N; ++c) {
      int free = 0;
      for (int r = 1; r <= N; ++r) {
        const bool before = r == a || below[static_cast<std::size_t>(r - 1)][static_cast<std::size_t>(a - 1)];
        const bool after = r == c || below[static_cast<std::size_t>(c - 1)][static_cast<std::size_t>(r - 1)];
        free += !before && !after;
      }
      INFO("rows " << a << " and " << c);
      CHECK(compiler::rows_between_at_most(b, a, c) == free);
      CHECK(free >= c - a - 1);
    }
}
