// Tests of the strips pass: quads and short-row turns chosen by a shortest path over bridges.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "analytic_warps.hpp"
#include "weave/compiler/link_strips.hpp"
#include "weave/diag/diagnostics.hpp"

using namespace weave;
using compiler::FaceKind;

namespace {

compiler::StitchMesh link(const std::vector<compiler::WarpPolyline>& ws, double apex_weight = 100.0,
                          double shear_weight = compiler::LinkOptions{}.shear_weight) {
  compiler::LinkOptions o;
  o.stitch_width_mm = 2.0;
  o.stitch_height_mm = 1.0;
  o.apex_weight = apex_weight;
  o.shear_weight = shear_weight;
  return compiler::link_strips(compiler::sample_warps(ws, 1.0), o);
}

int count(const compiler::StitchMesh& m, int col, FaceKind k) {
  int n = 0;
  for (int f : m.columns[static_cast<std::size_t>(col)]) n += m.faces[static_cast<std::size_t>(f)].kind == k;
  return n;
}

/// Every warp segment is used by exactly one face on each side it borders (full coverage).
void check_full_coverage(const compiler::StitchMesh& m, int col) {
  std::set<int> left, right;
  for (int f : m.columns[static_cast<std::size_t>(col)]) {
    const auto& face = m.faces[static_cast<std::size_t>(f)];
    if (face.left_seg >= 0) CHECK(left.insert(face.left_seg).second);
    if (face.right_seg >= 0) CHECK(right.insert(face.right_seg).second);
  }
  CHECK(static_cast<int>(left.size()) == m.warps[static_cast<std::size_t>(col)].segments());
  CHECK(static_cast<int>(right.size()) == m.warps[static_cast<std::size_t>(col) + 1].segments());
}

/// Faces of the columns `counted` accepts whose rung (a quad's segment midpoints, a triangle's base
/// midpoint to its apex) lies beyond 45 deg off the rows' square on a plate in the xy plane (warps
/// along y), and whether every warp segment on the surface is woven by a face.
struct Slant {
  int beyond = 0;
  bool all_woven = true;
};

template <class Counted>
Slant slant_of(const compiler::StitchMesh& m, Counted counted, bool quads_only) {
  Slant out;
  std::vector<std::set<int>> used(m.warps.size());
  auto mid = [](const std::vector<Eigen::Vector3d>& P, int seg) {
    return Eigen::Vector3d(0.5 * (P[static_cast<std::size_t>(seg)] + P[static_cast<std::size_t>(seg) + 1]));
  };
  for (const auto& face : m.faces) {
    const auto c = static_cast<std::size_t>(face.column);
    if (face.left_seg >= 0) used[c].insert(face.left_seg);
    if (face.right_seg >= 0) used[c + 1].insert(face.right_seg);
    if (!counted(face.column) || (quads_only && face.kind != FaceKind::quad)) continue;
    const auto& L = m.warps[c].points;
    const auto& R = m.warps[c + 1].points;
    const Eigen::Vector3d rung = face.kind == FaceKind::quad       ? Eigen::Vector3d(mid(R, face.right_seg) - mid(L, face.left_seg))
                                 : face.kind == FaceKind::tri_left ? Eigen::Vector3d(R[static_cast<std::size_t>(face.apex)] - mid(L, face.left_seg))
                                                                   : Eigen::Vector3d(mid(R, face.right_seg) - L[static_cast<std::size_t>(face.apex)]);
    out.beyond += std::asin(std::abs(rung.y()) / rung.norm()) * 180.0 / M_PI > 45.0;
  }
  for (std::size_t j = 0; j < m.warps.size(); ++j) {
    int on = 0;
    for (int seg = 0; seg < m.warps[j].segments(); ++seg) on += !m.warps[j].gap[static_cast<std::size_t>(seg)];
    out.all_woven = out.all_woven && static_cast<int>(used[j].size()) == on;
  }
  return out;
}

}  // namespace

TEST_CASE("strips: equal parallel warps give only quads", "[passes][strips]") {
  const auto m = link(test::plate_warps(2.0, 2.0, [](double) { return 0.0; }, [](double) { return 40.0; }));
  REQUIRE(m.columns_count() == 1);
  CHECK(count(m, 0, FaceKind::quad) == 40);
  CHECK(count(m, 0, FaceKind::tri_left) + count(m, 0, FaceKind::tri_right) == 0);
  CHECK(m.uncovered[0] == 0);
  check_full_coverage(m, 0);
}

TEST_CASE("strips: a longer left warp turns rows on the right, and vice versa", "[passes][strips]") {
  // 40 and 38 stitches: one turn (two triangles); the top edge slopes 45 degrees
  SECTION("left longer") {
    const auto m = link(test::plate_warps(2.0, 2.0, [](double) { return 0.0; }, [](double x) { return 40.0 - x; }));
    CHECK(count(m, 0, FaceKind::tri_left) == 2);
    CHECK(count(m, 0, FaceKind::tri_right) == 0);
    CHECK(m.columns[0].size() == 40);  // the longer warp's stitch count
    check_full_coverage(m, 0);
  }
  SECTION("right longer") {
    const auto m = link(test::plate_warps(2.0, 2.0, [](double) { return 0.0; }, [](double x) { return 38.0 + x; }));
    CHECK(count(m, 0, FaceKind::tri_right) == 2);
    CHECK(count(m, 0, FaceKind::tri_left) == 0);
    CHECK(m.columns[0].size() == 40);
    check_full_coverage(m, 0);
  }
}

TEST_CASE("strips: turns come in triangle pairs sharing an apex, with the documented segment parity",
          "[passes][strips]") {
  const auto m = link(test::cap_warps(46.0, test::kPi / 2, 2.0));
  for (int c = 0; c < m.columns_count(); ++c) {
    const auto& col = m.columns[static_cast<std::size_t>(c)];
    for (std::size_t k = 0; k < col.size(); ++k) {
      const auto& f = m.faces[static_cast<std::size_t>(col[k])];
      if (f.kind == FaceKind::tri_left && f.left_seg % 2 == 0) {
        REQUIRE(k + 1 < col.size());
        const auto& g = m.faces[static_cast<std::size_t>(col[k + 1])];
        CHECK(g.kind == FaceKind::tri_left);
        CHECK(g.apex == f.apex);
      }
      if (f.kind == FaceKind::tri_right && f.right_seg % 2 == 1) {
        REQUIRE(k + 1 < col.size());
        const auto& g = m.faces[static_cast<std::size_t>(col[k + 1])];
        CHECK(g.kind == FaceKind::tri_right);
        CHECK(g.apex == f.apex);
      }
    }
  }
}

TEST_CASE("strips: the apex attraction lines turns up across columns", "[passes][strips]") {
  // A trapezoid: every column needs the same number of turns on its right. The attraction on its
  // own (no shear term: lined up, this trapezoid's rows would slant beyond it; next test).
  const auto ws = test::plate_warps(20.0, 2.0, [](double) { return 0.0; }, [](double x) { return 60.0 - 1.2 * x; });
  auto spread = [&](double weight) {
    const auto m = link(ws, weight, 0.0);
    // mean distance from each turn apex (columns >= 1) to the nearest apex of the previous column
    double sum = 0;
    int n = 0;
    for (int c = 1; c < m.columns_count(); ++c)
      for (int f : m.columns[static_cast<std::size_t>(c)]) {
        const auto& face = m.faces[static_cast<std::size_t>(f)];
        if (face.kind != FaceKind::tri_left) continue;
        const auto p = m.warps[static_cast<std::size_t>(c) + 1].points[static_cast<std::size_t>(face.apex)];
        double best = -1;
        for (int g : m.columns[static_cast<std::size_t>(c) - 1]) {
          const auto& prev = m.faces[static_cast<std::size_t>(g)];
          if (prev.kind != FaceKind::tri_left) continue;
          const double d = (m.warps[static_cast<std::size_t>(c)].points[static_cast<std::size_t>(prev.apex)] - p).norm();
          best = best < 0 ? d : std::min(best, d);
        }
        if (best < 0) continue;
        sum += best;
        ++n;
      }
    REQUIRE(n > 0);
    return sum / n;
  };
  const double attracted = spread(100.0), free = spread(0.0);
  INFO("mean distance to the previous column's nearest turn: " << attracted << " mm attracted, " << free << " mm free");
  CHECK(attracted < 0.8 * free);
  CHECK(attracted < 2.5 * 2.0);  // within a few stitches: turns line up
}

TEST_CASE("strips: a turn that cannot line up goes to the equally good place nearer the previous column's turn",
          "[passes][strips][turns]") {
  // Three straight warps 80 mm long, 2 mm apart. Warp 1 has two bumps (1 mm more length each, at
  // y = 20 and 60): column 1 needs one turn, and any place between the bumps costs the same (the
  // rows there are one s_h off square either way). Warp 0 has the same bumps and one more (2 mm)
  // at y = c0: column 0 turns there. Column 1's place is at least 16 mm from column 0's turn, where
  // the attraction's Gaussian is flat to the last bit; its tail picks the end nearer c0.
  auto bumped = [](double x, std::vector<std::pair<double, double>> bumps) {
    compiler::WarpPolyline w;
    w.distance_mm = x;
    std::sort(bumps.begin(), bumps.end());
    w.points.emplace_back(x, 0.0, 0.0);
    for (const auto& [c, extra] : bumps) {
      const double h = std::sqrt((1.0 + extra / 2) * (1.0 + extra / 2) - 1.0);  // two legs of 1 mm along y
      w.points.emplace_back(x, c - 1, 0.0);
      w.points.emplace_back(x, c, h);
      w.points.emplace_back(x, c + 1, 0.0);
    }
    w.points.emplace_back(x, 80.0, 0.0);
    return w;
  };
  auto turn_y = [&](double c0, double tail) {
    const std::vector<compiler::WarpPolyline> ws{bumped(0, {{20, 1}, {60, 1}, {c0, 2}}), bumped(2, {{20, 1}, {60, 1}}),
                                                 bumped(4, {})};
    compiler::LinkOptions o;
    o.stitch_width_mm = 2.0;
    o.stitch_height_mm = 1.0;
    o.apex_tail = tail;
    const auto m = compiler::link_strips(compiler::sample_warps(ws, 1.0), o);
    std::vector<double> ys[2];
    for (int c = 0; c < 2; ++c)
      for (int f : m.columns[static_cast<std::size_t>(c)]) {
        const auto& face = m.faces[static_cast<std::size_t>(f)];
        CHECK(face.kind != FaceKind::tri_right);
        if (face.kind == FaceKind::tri_left)
          ys[c].push_back(m.warps[static_cast<std::size_t>(c) + 1].points[static_cast<std::size_t>(face.apex)].y());
      }
    REQUIRE(ys[0].size() == 2);  // one turn each
    REQUIRE(ys[1].size() == 2);
    CHECK(std::abs(ys[0][0] - c0) <= 3.0);
    INFO("c0 " << c0 << " tail " << tail << ": column 1 turns at y = " << ys[1][0]);
    CHECK(ys[1][0] >= 18.0);
    CHECK(ys[1][0] <= 62.0);
    return ys[1][0];
  };
  const double tail = compiler::LinkOptions{}.apex_tail;
  REQUIRE(tail > 0);
  CHECK(turn_y(76.0, tail) >= 56.0);  // the bump at 60 is the nearer end
  CHECK(turn_y(4.0, tail) <= 24.0);   // the bump at 20
  // Without the tail the search's order decides: the same place, wherever column 0 turned.
  CHECK(turn_y(76.0, 0.0) == turn_y(4.0, 0.0));
}

TEST_CASE("strips: the shear term keeps rows within the lock where the attraction would slant them", "[passes][strips][turns]") {
  // The trapezoid above: lining its turns up slants the rows before them. Each quad's shear is the
  // angle off square between its mid-rung (its sides' midpoints) and the warps (vertical here).
  const auto ws = test::plate_warps(20.0, 2.0, [](double) { return 0.0; }, [](double x) { return 60.0 - 1.2 * x; });
  auto sheared = [&](double shear_weight, double& worst) {
    const auto m = link(ws, 100.0, shear_weight);
    int beyond = 0;
    worst = 0;
    for (const auto& face : m.faces) {
      if (face.kind != FaceKind::quad) continue;
      const auto& L = m.warps[static_cast<std::size_t>(face.column)].points;
      const auto& R = m.warps[static_cast<std::size_t>(face.column) + 1].points;
      const auto l = static_cast<std::size_t>(face.left_seg), r = static_cast<std::size_t>(face.right_seg);
      const Eigen::Vector3d rung = 0.5 * (R[r] + R[r + 1]) - 0.5 * (L[l] + L[l + 1]);
      const double deg = std::asin(std::abs(rung.y()) / rung.norm()) * 180.0 / M_PI;
      worst = std::max(worst, deg);
      beyond += deg > 40.0;
    }
    // turns, never drops: every warp segment is woven by one of its two strips (a strip may leave a
    // step beside its neighbour's end to the strip on the warp's other side)
    std::vector<std::set<int>> used(m.warps.size());
    for (const auto& face : m.faces) {
      if (face.left_seg >= 0) used[static_cast<std::size_t>(face.column)].insert(face.left_seg);
      if (face.right_seg >= 0) used[static_cast<std::size_t>(face.column) + 1].insert(face.right_seg);
    }
    for (std::size_t j = 0; j < m.warps.size(); ++j) CHECK(static_cast<int>(used[j].size()) == m.warps[j].segments());
    return beyond;
  };
  double worst_free = 0, worst = 0;
  const int free = sheared(0.0, worst_free), priced = sheared(compiler::LinkOptions{}.shear_weight, worst);
  INFO("quads sheared beyond 40 deg: " << free << " (worst " << worst_free << " deg) attracted alone, " << priced
                                       << " (worst " << worst << " deg) with the shear term");
  CHECK(free > 0);
  CHECK(priced < free);
  CHECK(worst < worst_free);
}

TEST_CASE("strips: a warp overhanging a steep edge is left unlinked there", "[passes][strips]") {
  // 40 and 28 mm: the top edge drops 12 mm over one column, no bridge reaches the left warp's top
  const auto m = link(test::plate_warps(2.0, 2.0, [](double) { return 0.0; }, [](double x) { return 40.0 - 6 * x; }));
  CHECK(m.uncovered[0] >= 8);
  CHECK(m.columns[0].size() >= 28);
  CHECK(m.columns[0].size() <= 40);
}

TEST_CASE("strips: warps whose ends are offset leave the overhang unlinked", "[passes][strips]") {
  const auto m = link(test::plate_warps(2.0, 2.0, [](double x) { return 5.0 * x; }, [](double x) { return 30.0 + 5.0 * x; }));
  CHECK(m.uncovered[0] > 0);
  CHECK(m.uncovered[0] <= 24);
  CHECK(m.columns[0].size() >= 20);
}

TEST_CASE("strips: warps offset far along their length link their overlap only", "[passes][strips]") {
  // 100 mm each, the right one 40 mm higher: its bridges lie 19-21 coarse steps off the diagonal,
  // past the jumps that cross the rest of each row. The path starts and ends on a slanted bridge
  // (19 coarse steps left unlinked at each end of each warp) and turns onto the square diagonal and
  // back (two turns: cheaper than 31 slanted steps): 60 quads and 4 triangles.
  const auto m = link(test::plate_warps(2.0, 2.0, [](double x) { return 20.0 * x; }, [](double x) { return 100.0 + 20.0 * x; }));
  CHECK(m.uncovered[0] == 4 * 19);
  CHECK(count(m, 0, FaceKind::quad) == 60);
  CHECK(count(m, 0, FaceKind::tri_left) + count(m, 0, FaceKind::tri_right) == 4);
  // And the same warps the other way round: the bridges as far below the diagonal.
  const auto n = link(test::plate_warps(2.0, 2.0, [](double x) { return 40.0 - 20.0 * x; }, [](double x) { return 140.0 - 20.0 * x; }));
  CHECK(n.uncovered[0] == 4 * 19);
  CHECK(count(n, 0, FaceKind::quad) == 60);
  CHECK(count(n, 0, FaceKind::tri_left) + count(n, 0, FaceKind::tri_right) == 4);
}

TEST_CASE("strips: warps that never meet are refused with a message", "[passes][strips]") {
  auto ws = test::plate_warps(2.0, 2.0, [](double) { return 0.0; }, [](double) { return 20.0; });
  for (auto& p : ws[1].points) p.x() += 30.0;
  CHECK_THROWS_WITH(link(ws), Catch::Contains("never come within"));
}

TEST_CASE("strips: beside a neighbour's end the rows stay square, and every warp segment is still woven", "[passes][strips][ends]") {
  // A plate whose bottom edge climbs 3 mm a column: each strip's right warp starts 3 mm above its left
  // one, so reaching the right warp's first sample slants the bottom rung 56 deg. The left warp's
  // lowest steps lie beside the right one's end, and the strip to their left weaves them.
  const auto ws = test::plate_warps(10.0, 2.0, [](double x) { return 1.5 * x; }, [](double) { return 40.0; });
  auto slanted = [&](double end_skip_weight, bool& all_woven) {
    compiler::LinkOptions o;
    o.stitch_width_mm = 2.0;
    o.stitch_height_mm = 1.0;
    o.end_skip_weight = end_skip_weight;
    const auto sl = slant_of(compiler::link_strips(compiler::sample_warps(ws, 1.0), o), [](int col) { return col > 0; }, true);  // warp 1 has no strip on its left
    all_woven = sl.all_woven;
    return sl.beyond;
  };
  bool woven_full = false, woven = false;
  const int full = slanted(1e9, woven_full), priced = slanted(compiler::LinkOptions{}.end_skip_weight, woven);
  INFO("quads beyond 45 deg off square: " << full << " at a full skip beside the ends, " << priced << " at end_skip_weight");
  CHECK(full > 0);
  CHECK(priced == 0);
  CHECK(woven_full);
  CHECK(woven);
}

TEST_CASE("strips: at lips where both warps have gaps the rows stay square, and every warp segment is still woven",
          "[passes][strips][gaps]") {
  // A plate with a hole that narrows to the right, like an armhole's lower corner: warps 2-6
  // (x = 4..12 mm) leave the plate at y = 10 + 2.5 x and come back at y = 30 + x, so in every strip
  // between them both warps have gaps, the right one's lower lip 5 mm above the left one's and its
  // upper lip 2 mm above: the right warp's steps below its lower lip face the left warp's gap.
  // Priced as full skips (vest12, where both warps have gaps) the strip links them from the left
  // warp's lip with rungs beyond 45 deg; priced at gap_skip_weight between the other warp's lips
  // none is, and every warp segment on the plate is still woven by one of its strips.
  const double lower = 2.5, upper = 1.0;
  std::vector<compiler::WarpPolyline> ws;
  for (int j = 0; j <= 8; ++j) {
    const double x = 2.0 * j;
    compiler::WarpPolyline w;
    w.distance_mm = x;
    auto piece = [&](double y0, double y1) {
      const int n = static_cast<int>(std::ceil((y1 - y0) / 0.25));
      for (int i = 0; i <= n; ++i) w.points.emplace_back(x, y0 + (y1 - y0) * i / n, 0.0);
    };
    if (j < 2 || j > 6) {
      piece(0.0, 60.0);
    } else {
      piece(0.0, 10.0 + lower * x);
      w.piece_begin.push_back(static_cast<int>(w.points.size()));
      piece(30.0 + upper * x, 60.0);
    }
    ws.push_back(std::move(w));
  }
  auto slanted = [&](double gap_skip_weight, bool& all_woven) {
    compiler::LinkOptions o;
    o.stitch_width_mm = 2.0;
    o.stitch_height_mm = 1.0;
    o.gap_skip_weight = gap_skip_weight;
    const auto sl = slant_of(compiler::link_strips(compiler::sample_warps(ws, 1.0), o), [](int col) { return col >= 2 && col <= 5; }, false);  // both warps with gaps
    all_woven = sl.all_woven;
    return sl.beyond;
  };
  bool woven_full = false, woven = false;
  const int full = slanted(1e9, woven_full), priced = slanted(compiler::LinkOptions{}.gap_skip_weight, woven);
  INFO("faces beyond 45 deg off square in strips whose warps both have gaps: " << full << " at a full skip beside the gaps, "
                                                                                  << priced << " at gap_skip_weight");
  CHECK(full > 0);
  CHECK(priced == 0);
  CHECK(woven_full);
  CHECK(woven);
}
