// Tests of weave::predict::coarsened: every other row and warp, rest lengths summed from the fine fabric.
#include <catch2/catch.hpp>

#include "weave/predict/coarse.hpp"
#include "weave/wcode/wcode_reader.hpp"

using namespace weave;

namespace {

double rest_of(const predict::Fabric& f, predict::Thread t, int warp, int row) {
  for (const auto& s : f.segments)
    if (s.thread == t && s.warp == warp && s.row == row) return s.rest_mm;
  return -1.0;
}

}  // namespace

TEST_CASE("coarse: every other row and warp, the rests they span summed, held warps and narrow rows kept", "[predict][coarse]") {
  // 5 rows x 5 warps at s_h = 1 mm; row 2 holds warp 3 (sewn to row 1); row 5 weaves warps 1-4 only.
  const wcode::CheckResult checked = wcode::check_wcode(diag::SourceFile(
      "t.wcode",
      "@stitch width_mm=2 height_mm=1\nA\n@row index=1 length_mm=8\nB01010\nC11111\nD1\n"
      "@row index=2 length_mm=8\nB10001\nC11011\nD0\n@row index=3 length_mm=8\nB01010\nC11111\nD1\n"
      "@row index=4 length_mm=8\nB10101\nC11111\nD0\n@row index=5 length_mm=6\nB01010\nC11110\nD1\nE\n"));
  INFO(checked.diagnostics.str());
  REQUIRE(checked.ok());
  const predict::Fabric fine = predict::fabric_of(checked.program);
  const predict::CoarseFabric c = predict::coarsened(fine);
  const predict::Fabric& f = c.fabric;
  CHECK(f.rows == 3);   // fine rows 1, 3, 5
  CHECK(f.warps == 3);  // fine warps 1, 3, 5
  CHECK(f.stitch_width_mm == fine.stitch_width_mm);
  // Rows 1 and 3 across warps 1-5; row 5's range 1-4 shrinks to the kept warps 1 and 3.
  CHECK(f.first_warp == std::vector<int>{1, 1, 1});
  CHECK(f.last_warp == std::vector<int>{3, 3, 2});
  REQUIRE(f.nodes.size() == 3 + 3 + 2);
  REQUIRE(c.fine.size() == f.nodes.size());
  CHECK(c.fine[static_cast<std::size_t>(f.node(2, 2))] == fine.node(3, 3));
  CHECK(c.fine[static_cast<std::size_t>(f.node(3, 2))] == fine.node(5, 3));
  CHECK(f.node(3, 3) == -1);
  // Weft: two fine columns of 2 mm each; row 5: two of its three 2 mm columns.
  CHECK(rest_of(f, predict::Thread::weft, 1, 1) == Approx(4.0));
  CHECK(rest_of(f, predict::Thread::weft, 2, 2) == Approx(4.0));
  CHECK(rest_of(f, predict::Thread::weft, 1, 3) == Approx(4.0));
  CHECK(f.row_length_mm == std::vector<double>{8.0, 8.0, 4.0});
  // Warp: two releases between fine rows 1 and 3, but warp 3 was held in row 2: one.
  CHECK(rest_of(f, predict::Thread::warp, 1, 2) == Approx(2.0));
  CHECK(rest_of(f, predict::Thread::warp, 2, 2) == Approx(1.0));
  CHECK(rest_of(f, predict::Thread::warp, 3, 2) == Approx(2.0));
  CHECK(rest_of(f, predict::Thread::warp, 3, 3) == -1.0);  // no pick of warp 5 in row 5
  // Cells: two between coarse rows 1 and 2, one between 2 and 3 (row 3 weaves column 1 only).
  REQUIRE(f.cells.size() == 3);
  const predict::Cell& held = f.cells[1];
  CHECK(held.column == 2);
  CHECK(held.rest_width_mm == Approx(4.0));
  CHECK(held.rest_height_mm == Approx(0.5 * (1.0 + 2.0)));
}

TEST_CASE("coarse: prolongate moves the fine start by the coarse displacements, linear between coarse nodes", "[predict][coarse]") {
  // The fabric of the first test: 5 rows x 5 warps, row 5 weaves warps 1-4 only.
  const wcode::CheckResult checked = wcode::check_wcode(diag::SourceFile(
      "t.wcode",
      "@stitch width_mm=2 height_mm=1\nA\n@row index=1 length_mm=8\nB01010\nC11111\nD1\n"
      "@row index=2 length_mm=8\nB10001\nC11011\nD0\n@row index=3 length_mm=8\nB01010\nC11111\nD1\n"
      "@row index=4 length_mm=8\nB10101\nC11111\nD0\n@row index=5 length_mm=6\nB01010\nC11110\nD1\nE\n"));
  REQUIRE(checked.ok());
  const predict::Fabric fine = predict::fabric_of(checked.program);
  const predict::CoarseFabric c = predict::coarsened(fine);
  // The start: a wavy sheet (its detail between coarse nodes must survive); the coarse nodes moved
  // by a field linear in row and warp.
  Eigen::MatrixXd X0(static_cast<Eigen::Index>(fine.nodes.size()), 3);
  for (std::size_t i = 0; i < fine.nodes.size(); ++i)
    X0.row(static_cast<Eigen::Index>(i)) << 2.0 * fine.nodes[i].warp, fine.nodes[i].row, 0.3 * ((fine.nodes[i].row + fine.nodes[i].warp) % 2);
  auto field = [](int row, int warp) { return Eigen::RowVector3d(0.1 * warp + 0.2 * row, 0.3 * row, 1.0 - 0.05 * warp); };
  Eigen::MatrixXd Xc = predict::restrict_to(c, X0);
  for (std::size_t i = 0; i < c.fine.size(); ++i) {
    const predict::Node& n = fine.nodes[static_cast<std::size_t>(c.fine[i])];
    Xc.row(static_cast<Eigen::Index>(i)) += field(n.row, n.warp);
  }
  const Eigen::MatrixXd X = predict::prolongate(c, fine, Xc, X0);
  REQUIRE(X.rows() == X0.rows());
  auto moved = [&](int row, int warp) {
    const int n = fine.node(row, warp);
    REQUIRE(n >= 0);
    return Eigen::RowVector3d(X.row(n) - X0.row(n));
  };
  // The coarse nodes where the coarse solve put them.
  for (std::size_t i = 0; i < c.fine.size(); ++i) CHECK((X.row(c.fine[i]) - Xc.row(static_cast<Eigen::Index>(i))).norm() < 1e-12);
  // Between coarse nodes along a kept row, then along a warp: the linear field exactly.
  for (const auto& [row, warp] : {std::pair{1, 2}, std::pair{3, 4}, std::pair{2, 1}, std::pair{2, 2}, std::pair{4, 2}, std::pair{4, 3}})
    CHECK((moved(row, warp) - field(row, warp)).norm() < 1e-12);
  // Beyond the last coarse node of row 5 (warp 4; warp 5 is not woven there): that node's displacement.
  CHECK((moved(5, 4) - field(5, 3)).norm() < 1e-12);
  // A constant displacement moves every node by it.
  const Eigen::MatrixXd Y = predict::prolongate(c, fine, predict::restrict_to(c, X0).rowwise() + Eigen::RowVector3d(1, -2, 3), X0);
  CHECK(((Y - X0).rowwise() - Eigen::RowVector3d(1, -2, 3)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("coarse: the weights keep the fine fabric's balance of stretch, shear, bending and pull", "[predict][coarse]") {
  predict::Weights w;
  w.shear = 0.02;
  w.bending = 0.008;
  w.pull = 0.3;
  const predict::Weights c = predict::coarse_weights(w);
  CHECK(c.stretch == w.stretch);
  CHECK(c.lock_deg == w.lock_deg);
  CHECK(c.shear == Approx(0.01));
  CHECK(c.bending == Approx(0.001));
  CHECK(c.pull == Approx(0.6));
}
