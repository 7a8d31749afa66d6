// Tests of the knitmap pass (row tracing, ordering, rule-4 repair) and of its rule check.
#include <catch2/catch.hpp>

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
