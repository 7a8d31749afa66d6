// Tests of the weaving pass: warps released exactly where kept stitches use them; the W-code recounted.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "analytic_warps.hpp"
#include "recount_wcode.hpp"
#include "weave/compiler/build_knit_map.hpp"
#include "weave/compiler/length_control.hpp"
#include "weave/compiler/surface.hpp"
#include "weave/compiler/weave_from_mesh.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_writer.hpp"

using namespace weave;

namespace {

struct Passes {
  compiler::StitchMesh mesh;
  compiler::KnitMapBuild build;
};

/// The passes up to the knitting map, run one by one as compile_warps runs them.
Passes run(const std::vector<compiler::WarpPolyline>& ws, double s_w, double s_h) {
  compiler::LinkOptions o;
  o.stitch_width_mm = s_w;
  o.stitch_height_mm = s_h;
  Passes p{compiler::link_strips(compiler::sample_warps(ws, s_h), o), {}};
  std::vector<double> L;
  for (const auto& w : p.mesh.warps) L.push_back(w.length_mm);
  std::vector<std::pair<double, double>> target;
  for (const auto& b : compiler::column_bounds(L, s_h)) target.emplace_back(b.lo, b.hi);
  p.build = compiler::build_knit_map(p.mesh, target);
  return p;
}

/// Per warp (0-based): the distinct segments kept faces use, straight from the faces.
std::vector<std::set<int>> mesh_segments(const Passes& p) {
  std::vector<std::set<int>> used(p.mesh.warps.size());
  for (std::size_t f = 0; f < p.mesh.faces.size(); ++f) {
    if (p.build.face_row[f] == 0) continue;
    const auto& face = p.mesh.faces[f];
    if (face.left_seg >= 0) used[static_cast<std::size_t>(face.column)].insert(face.left_seg);
    if (face.right_seg >= 0) used[static_cast<std::size_t>(face.column) + 1].insert(face.right_seg);
  }
  return used;
}

/// The warps x = 0, 2, ..., 40 mm of a plate from y = 0 to `top`, with a notch cut in from its
/// left side between y = `notch_lo` and `notch_hi`: the warps left of x = 10 have two pieces.
std::vector<compiler::WarpPolyline> notched_plate(double notch_lo, double notch_hi, double top) {
  std::vector<compiler::WarpPolyline> warps;
  for (int k = 0; k <= 20; ++k) {
    compiler::WarpPolyline w;
    const double x = 2.0 * k;
    w.distance_mm = x;
    auto piece = [&](double y0, double y1) {
      const int n = static_cast<int>(std::ceil((y1 - y0) / 0.25));
      for (int i = 0; i <= n; ++i) w.points.emplace_back(x, y0 + (y1 - y0) * i / n, 0.0);
    };
    piece(0.0, x < 10 ? notch_lo : top);
    if (x < 10) {
      w.piece_begin.push_back(static_cast<int>(w.points.size()));
      piece(notch_hi, top);
    }
    warps.push_back(std::move(w));
  }
  return warps;
}

compiler::SurfaceJob job(double s_w, double s_h) {
  compiler::SurfaceJob j;
  j.piece = "p";
  j.stitch_width_mm = s_w;
  j.stitch_height_mm = s_h;
  return j;
}

}  // namespace

TEST_CASE("weaving: a warp is released in a row exactly when a kept stitch of that row has it as a side",
          "[passes][weaving]") {
  const auto p = run(test::cap_warps(30.0, test::kPi / 2, 2.0, 1.0), 2.0, 1.0);
  const auto w = compiler::weave_from_mesh(p.mesh, p.build, 1.0);
  std::set<std::pair<int, int>> expect;  // (knitting row, 1-based warp)
  for (std::size_t f = 0; f < p.mesh.faces.size(); ++f) {
    const int row = p.build.face_row[f];
    if (row == 0) continue;
    const auto& face = p.mesh.faces[f];
    if (face.left_seg >= 0) expect.insert({row, face.column + 1});
    if (face.right_seg >= 0) expect.insert({row, face.column + 2});
  }
  int turns_held = 0;
  for (int i = 1; i <= p.build.map.rows(); ++i)
    for (int j = 1; j <= p.build.map.cols() + 1; ++j) {
      const bool released = w.weaving.at(i + 1, j) != wcode::Weave::blue;
      INFO("knitting row " << i << ", warp " << j);
      CHECK(released == (expect.count({i, j}) > 0));
    }
  // The apex warp of a kept turn triangle is held in that row unless another stitch uses it.
  for (std::size_t f = 0; f < p.mesh.faces.size(); ++f) {
    const auto& face = p.mesh.faces[f];
    const int row = p.build.face_row[f];
    if (row == 0 || face.kind == compiler::FaceKind::quad) continue;
    const int apex_warp = face.kind == compiler::FaceKind::tri_left ? face.column + 2 : face.column + 1;
    if (expect.count({row, apex_warp})) continue;
    CHECK(w.weaving.at(row + 1, apex_warp) == wcode::Weave::blue);
    ++turns_held;
  }
  CHECK(turns_held > 0);  // a hemisphere has turns, whose apices Steps 1-5 would release
}

TEST_CASE("weaving: the W-code's C bits recount the report's stitches and the stitch mesh's segments",
          "[passes][weaving]") {
  struct Case {
    const char* what;
    std::vector<compiler::WarpPolyline> warps;
    double s_h;
  };
  const std::vector<Case> cases{{"hemisphere", test::cap_warps(46.0, test::kPi / 2, 2.0, 1.0), 1.05},
                                {"cap", test::cap_warps(50.0, 55 * test::kPi / 180, 2.0), 0.9},
                                {"cylinder", test::cylinder_warps(30.0, 2.0, 80.0, 2.0), 1.0}};
  for (const auto& c : cases) {
    INFO(c.what);
    const auto res = compiler::compile_warps(job(2.0, c.s_h), c.warps);
    const std::string text = wcode::write_wcode(wcode::make_program(res.weaving));
    std::istringstream in(text);
    const auto bits = test::recount_c_bits(in);
    const auto segs = mesh_segments(run(c.warps, 2.0, c.s_h));
    REQUIRE(bits.size() == res.warps.size());
    REQUIRE(segs.size() == res.warps.size());
    int long_warps = 0, within = 0;
    for (std::size_t j = 0; j < bits.size(); ++j) {
      INFO("warp " << j + 1);
      CHECK(res.warps[j].stitches == bits[j]);
      CHECK(static_cast<int>(segs[j].size()) == bits[j]);
      CHECK(res.warps[j].mapped_length_mm == Approx(bits[j] * c.s_h));
      const double err = std::abs(bits[j] * c.s_h - res.warps[j].length_mm);
      CHECK(err <= 3 * c.s_h);
      if (res.warps[j].length_mm >= 20) {
        ++long_warps;
        within += err <= c.s_h + 1e-9;
      }
    }
    CHECK(within >= 0.97 * long_warps);
    CHECK(res.stats.at("warps_20mm") == long_warps);
    CHECK(res.stats.at("warps_20mm_within_one_stitch") == within);
  }
}

TEST_CASE("weaving: the lengths plot is a PNG as wide as the warps need", "[passes][weaving]") {
  const auto res = compiler::compile_warps(job(2.0, 1.0), test::cap_warps(46.0, test::kPi / 2, 2.0, 1.0));
  const std::string& png = res.lengths_png;
  REQUIRE(png.size() > 24);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  CHECK(be32(16) >= 4 * res.warps.size());  // IHDR width
  CHECK(be32(20) > 400);                    // two panels
}

TEST_CASE("knitmap: on hemispheres a clean layout is kept and no repair drops a warp's stitch",
          "[passes][knitmap]") {
  for (double R : {25.0, 46.0}) {
    INFO("R = " << R);
    const auto p = run(test::cap_warps(R, test::kPi / 2, 2.0, 1.0), 2.0, 1.05);
    CHECK(p.build.dropped_stitches == 0);
    const auto segs = mesh_segments(p);
    for (std::size_t j = 0; j < segs.size(); ++j) {
      int on_surface = 0;
      for (char g : p.mesh.warps[j].gap) on_surface += g == 0;
      CHECK(static_cast<int>(segs[j].size()) == on_surface);
    }
  }
}

TEST_CASE("weaving: a warp across a notch floats the gap's length in the rows between its lips, as far as they go",
          "[passes][weaving][floats]") {
  // A 40 x 60 mm plate with a notch cut in from its left side between y = 20 and y = 35: the warps
  // left of x = 10 leave the surface there and come back, like the vest front's at its armholes.
  const double s_h = 1.0, notch_lo = 20.0, notch_hi = 35.0, gap = notch_hi - notch_lo;
  const std::vector<compiler::WarpPolyline> warps = notched_plate(notch_lo, notch_hi, 60.0);
  const auto p = run(warps, 2.0, s_h);
  const auto w = compiler::weave_from_mesh(p.mesh, p.build, s_h);
  int floated = 0, short_floats = 0;
  for (std::size_t j = 0; j < warps.size(); ++j) {
    INFO("warp " << j + 1);
    const int warp = static_cast<int>(j) + 1;
    if (warps[j].piece_begin.size() == 1) {
      CHECK(w.float_mm[j] == 0);
      CHECK(w.float_stitches[j] == 0);
      continue;
    }
    // The rows between the last pick below the gap and the first above it, from the kept faces.
    const auto& gaps = p.mesh.warps[j].gap;
    const int gap_at = static_cast<int>(std::find(gaps.begin(), gaps.end(), 1) - gaps.begin());
    int below = 0, above = 0;
    for (std::size_t f = 0; f < p.mesh.faces.size(); ++f) {
      const auto& face = p.mesh.faces[f];
      const int row = p.build.face_row[f];
      const int seg = face.column == static_cast<int>(j) ? face.left_seg : face.column + 1 == static_cast<int>(j) ? face.right_seg : -1;
      if (row == 0 || seg < 0) continue;
      if (seg < gap_at) below = std::max(below, row);
      if (seg > gap_at && (above == 0 || row < above)) above = row;
    }
    REQUIRE(below > 0);
    REQUIRE(above > below + 1);
    int releases = 0;
    for (int i = 1; i <= p.build.map.rows(); ++i) {
      const bool released = w.weaving.at(i + 1, warp) != wcode::Weave::blue;
      if (i > below && i < above) {
        releases += released;
        // A float is released with the jacquard down, like the warps beside it outside the row.
        CHECK(w.weaving.at(i + 1, warp) != wcode::Weave::magenta);
      } else {
        CHECK(released == w.usage.used(i, warp));
      }
    }
    CHECK(w.float_mm[j] == Approx(gap).margin(0.01));
    CHECK(w.float_stitches[j] == releases);
    // The warp's whole release rounded once (what its woven pairs' rounding left, within one s_h of
    // the gap), or one in every row between the lips when they are fewer.
    const int woven = w.usage.count(warp);
    const int whole = static_cast<int>(std::lround((p.mesh.warps[j].length_mm + gap) / s_h)) - woven;
    CHECK(releases == std::min(std::clamp(whole, static_cast<int>(gap / s_h) - 1, static_cast<int>(gap / s_h) + 1), above - below - 1));
    CHECK(releases > 0);
    short_floats += releases * s_h < gap - s_h;
    ++floated;
  }
  CHECK(floated == 5);
  // Each float knows the most rows any row order could give it: at least the rows it has.
  for (const auto& g : w.floats) {
    INFO("warp " << g.warp);
    CHECK(g.rows_most == compiler::rows_between_at_most(p.build, g.below, g.above));
    CHECK(g.rows_most >= g.rows_free);
    CHECK(g.releases == std::min(g.wanted, g.rows_free));
  }
  // Length control counts the floats apart: on the surface every warp is within one stitch of its
  // isocurve, and the floats left short by the rows between the lips are named.
  const auto res = compiler::compile_warps(job(2.0, s_h), warps);
  for (const auto& r : res.warps) {
    INFO("warp " << r.index);
    CHECK(r.mapped_length_mm == Approx(r.stitches * s_h));
    CHECK(std::abs((r.stitches - r.float_stitches) * s_h - r.length_mm) <= s_h + 1e-9);
  }
  CHECK(res.stats.at("gap_floats") == 5);
  CHECK(res.stats.at("gap_floats_short") == short_floats);
  bool named = short_floats == 0;
  for (const auto& d : res.warnings) named = named || d.message.find("float shorter than the gap") != std::string::npos;
  CHECK(named);
}

TEST_CASE("weaving: a warp's woven pairs and its float are rounded once for the warp, not each on its own",
          "[passes][weaving][floats]") {
  // A 40 x 60.4 mm plate with a notch from y = 20 to 29.45 left of x = 10: each notched warp has
  // 50.95 mm of pieces, woven as 25 pairs (50 s_h, 0.95 short), and a 9.45 mm gap. Rounded on its
  // own the float was 9 (0.45 short): 59 releases for 60.4 mm, 1.4 s_h short. Rounded for the warp
  // it takes up the pairs' shortfall: 10, and the warp is within one s_h (the vest front's corner
  // pieces at s_h = 0.5 mm, corner15).
  const double s_h = 1.0, notch_lo = 20.0, notch_hi = 29.45, top = 60.4, gap = notch_hi - notch_lo;
  const std::vector<compiler::WarpPolyline> warps = notched_plate(notch_lo, notch_hi, top);
  const auto p = run(warps, 2.0, s_h);
  const auto w = compiler::weave_from_mesh(p.mesh, p.build, s_h, 2);
  int floated = 0;
  for (std::size_t j = 0; j < warps.size(); ++j) {
    if (warps[j].piece_begin.size() == 1) continue;
    INFO("warp " << j + 1);
    const int woven = w.usage.count(static_cast<int>(j) + 1);
    REQUIRE(p.mesh.warps[j].length_mm == Approx(top - gap));
    CHECK(woven == 50);
    CHECK(w.float_mm[j] == Approx(gap));
    CHECK(w.float_stitches[j] == 10);
    CHECK(std::abs((woven + w.float_stitches[j]) * s_h - (top - gap + w.float_mm[j])) <= s_h);
    CHECK(std::abs(w.float_stitches[j] * s_h - w.float_mm[j]) <= s_h);
    ++floated;
  }
  CHECK(floated == 5);
}

TEST_CASE("weaving: a float's most releases a row come from the machine's stitch_height_max over s_h",
          "[passes][weaving][floats]") {
  CHECK(compiler::float_releases_per_row(1.16, std::nullopt) == 1);  // no machine: one a row
  CHECK(compiler::float_releases_per_row(1.16, 4.0) == 3);           // the prototype at the vest's s_h
  CHECK(compiler::float_releases_per_row(0.8, 4.0) == 5);            // a whole number of s_h allows that many
  CHECK(compiler::float_releases_per_row(4.0, 4.0) == 1);            // s_h = stitch_height_max: one, as before
  CHECK(compiler::float_releases_per_row(0.25, 4.0) == wcode::kMaxReleasesPerRow);  // 16 s_h, but 8 C lines
  CHECK(compiler::float_releases_per_row(1.0, 1.999) == 1);
  // The cap is what the W-code check allows: cap x s_h within stitch_height_max + 1e-9 mm, one more
  // beyond it, even where s_h is a hair above max / n (review14).
  for (const double s_h : {0.8, 1.16, 4.0 / (2 - 0.75e-9), 4.0 / (3 - 1.5e-9), 4.0 / (5 - 2e-9), 1.0 + 1e-12}) {
    const int cap = compiler::float_releases_per_row(s_h, 4.0);
    INFO("s_h " << s_h << ": cap " << cap);
    CHECK(cap * s_h <= 4.0 + 1e-9);
    if (cap < wcode::kMaxReleasesPerRow) CHECK((cap + 1) * s_h > 4.0 + 1e-9);
  }
}

TEST_CASE("weaving: a float with fewer rows than its gap needs releases up to the cap a row, the rows evenly",
          "[passes][weaving][floats]") {
  // A quarter annulus (radii 10-50 mm) whose warps are its arcs about the centre (the source), with a
  // wedge between 30 and 60 degrees cut out beyond r = 25 mm: the outer arcs leave it and come back,
  // their lips up to 2 x 50 sin 15 deg = 25.9 mm apart, while the rows between run across the arcs
  // inside the wedge's tip, about 25 mm x pi / 6 = 13 mm long: one release a row leaves them short.
  const double s_h = 1.0, a0 = test::kPi / 6, a1 = test::kPi / 3, r_cut = 25.0;
  std::vector<compiler::WarpPolyline> warps;
  for (int k = 0; k <= 20; ++k) {
    compiler::WarpPolyline w;
    const double r = 10.0 + 2.0 * k;
    w.distance_mm = r;
    auto piece = [&](double t0, double t1) {
      const int n = static_cast<int>(std::ceil(r * (t1 - t0) / 0.25));
      for (int i = 0; i <= n; ++i) {
        const double t = t0 + (t1 - t0) * i / n;
        w.points.emplace_back(r * std::cos(t), r * std::sin(t), 0.0);
      }
    };
    if (r < r_cut) {
      piece(0.0, test::kPi / 2);
    } else {
      piece(0.0, a0);
      w.piece_begin.push_back(static_cast<int>(w.points.size()));
      piece(a1, test::kPi / 2);
    }
    warps.push_back(std::move(w));
  }
  const auto p = run(warps, 2.0, s_h);
  int shorter = 0;
  for (int per_row : {1, 2, 3, wcode::kMaxReleasesPerRow}) {
    INFO(per_row << " a row at most");
    const auto w = compiler::weave_from_mesh(p.mesh, p.build, s_h, per_row);
    REQUIRE(w.floats.size() == 13);
    for (const auto& g : w.floats) {
      INFO("warp " << g.warp << ": " << g.rows_free << " rows for " << g.wanted << " releases");
      const double r = 10.0 + 2.0 * (g.warp - 1);
      CHECK(g.gap_mm == Approx(2 * r * std::sin((a1 - a0) / 2)).margin(0.01));
      // One gap a warp: it wants the warp's whole release rounded once, within one s_h of the gap.
      CHECK(std::abs(g.wanted - g.gap_mm / s_h) <= 1 + 1e-9);
      CHECK(std::abs(w.usage.count(g.warp) + g.wanted - (p.mesh.warps[static_cast<std::size_t>(g.warp - 1)].length_mm + g.gap_mm) / s_h) <= 1 + 1e-9);
      REQUIRE(g.rows_free > 0);
      CHECK(g.per_row == per_row);
      CHECK(g.releases == std::min(g.wanted, g.rows_free * per_row));
      shorter += g.rows_free < g.wanted;
      // Every row between the lips releases floor(n / rows) or one more, never above the cap; the
      // sum is the float's releases, and the W-code's recount says the same.
      int sum = 0, least = per_row, most = 0;
      for (int i = g.below + 1; i < g.above; ++i) {
        CHECK_FALSE(w.usage.used(i, g.warp));
        const int n = w.weaving.releases(i + 1, g.warp);
        sum += n;
        least = std::min(least, n);
        most = std::max(most, n);
        if (n > 0) CHECK(w.weaving.at(i + 1, g.warp) == wcode::Weave::green);
      }
      CHECK(sum == g.releases);
      CHECK(most <= per_row);
      CHECK(most - least <= 1);
      CHECK(w.float_stitches[static_cast<std::size_t>(g.warp - 1)] == g.releases);
    }
    // A woven cell releases one stitch height, whatever the cap.
    for (int i = 1; i <= p.build.map.rows(); ++i)
      for (int j = 1; j <= p.build.map.cols() + 1; ++j)
        if (w.usage.used(i, j)) CHECK(w.weaving.releases(i + 1, j) == 1);
    // The woven stitches count every release: on the surface the warps stay within one stitch.
    const auto woven = wcode::woven_stitches(w.weaving);
    for (std::size_t j = 0; j < woven.size(); ++j) {
      const double on_surface = (woven[j] - w.float_stitches[j]) * s_h;
      CHECK(std::abs(on_surface - p.mesh.warps[j].length_mm) <= s_h + 1e-9);
    }
  }
  CHECK(shorter > 0);  // the case is the one the cap is for: fewer rows than the gap needs releases
  // Through the pipeline: without a machine one a row, and all 13 floats are named short; with the
  // prototype's 4 mm at s_h = 1 mm (4 a row) each float is its gap's length and none is named.
  auto with = [&](std::optional<double> height_max) {
    compiler::SurfaceJob j = job(2.0, s_h);
    j.stitch_height_max_mm = height_max;
    return compiler::compile_warps(j, warps);
  };
  auto named = [](const compiler::SurfaceResult& r) {
    for (const auto& d : r.warnings)
      if (d.message.find("float shorter than the gap") != std::string::npos) return d.message;
    return std::string();
  };
  const auto none = with(std::nullopt);
  CHECK(none.stats.at("gap_float_releases_per_row_max") == 1);
  CHECK(none.stats.at("gap_floats_short") == 13);
  CHECK_THAT(named(none), Catch::Contains("at most 1 stitch height a row: no machine given"));
  const auto four = with(4.0);
  CHECK(four.stats.at("gap_float_releases_per_row_max") == 4);
  CHECK(four.stats.at("gap_floats_short") == 0);
  CHECK(named(four).empty());
  for (const auto& r : four.warps) {
    INFO("warp " << r.index);
    CHECK(std::abs(r.float_stitches * s_h - r.float_mm) <= s_h + 1e-9);
  }
  // Every release against the arc with its gap bridged: one stitch at most, the warp rounded once
  // (the float takes up its woven pairs' rounding); without the cap every floated warp is off by more.
  CHECK(four.stats.at("worst_released_error_stitches") <= 1.0 + 1e-9);
  CHECK(none.stats.at("warps_20mm_released_within_one_stitch") == none.stats.at("warps_20mm") - 13);
  // A machine of 2 mm gives two a row: the outer floats stay short, and the advice names the cap.
  const auto two = with(2.0);
  CHECK(two.stats.at("gap_floats_short") > 0);
  CHECK(two.stats.at("gap_floats_short") < 13);
  CHECK(two.stats.at("gap_float_releases") > none.stats.at("gap_float_releases"));
  CHECK_THAT(named(two), Catch::Contains("at most 2 stitch heights a row: the machine's stitch_height_max, 2 mm, over "
                                         "s_h, 1 mm, and at most 8 C lines"));
  CHECK_THAT(named(two), Catch::Contains("a smaller stitch height, or a machine with a larger `stitch_height_max`"));
  // At s_h = stitch_height_max one a row: the W-code as without a machine.
  const auto one = with(s_h);
  CHECK(one.stats.at("gap_float_releases_per_row_max") == 1);
  CHECK(one.stats.at("gap_float_releases") == none.stats.at("gap_float_releases"));
  CHECK(wcode::woven_stitches(one.weaving) == wcode::woven_stitches(none.weaving));
}
