// Tests of the samples pass: arc-length resampling of warp isocurves.
#include <catch2/catch.hpp>

#include "analytic_warps.hpp"
#include "weave/compiler/sample_warps.hpp"
#include "weave/diag/diagnostics.hpp"

using namespace weave;

TEST_CASE("samples: even segment counts close to length / s_h, ends kept", "[passes][samples]") {
  const auto ws = test::cap_warps(40.0, test::kPi / 2, 2.0);
  for (double s_h : {0.8, 1.0, 1.3}) {
    const auto out = compiler::sample_warps(ws, s_h);
    REQUIRE(out.size() == ws.size());
    for (std::size_t j = 0; j < ws.size(); ++j) {
      const auto& s = out[j];
      CHECK(s.segments() % 2 == 0);
      CHECK(s.segments() >= 2);
      CHECK(s.distance_mm == ws[j].distance_mm);
      CHECK((s.points.front() - ws[j].points.front()).norm() < 1e-12);
      CHECK((s.points.back() - ws[j].points.back()).norm() < 1e-12);
      if (s.length_mm > 2 * s_h) CHECK(std::abs(s.segments() - s.length_mm / s_h) <= 1.0 + 1e-9);
    }
  }
}

TEST_CASE("samples: equal arc-length spacing on a circle arc", "[passes][samples]") {
  const auto ws = test::cap_warps(30.0, test::kPi / 2, 2.0, 0.0, 0.01);
  const auto out = compiler::sample_warps({ws[ws.size() / 2]}, 1.0);
  const auto& p = out[0].points;
  const double chord = (p[1] - p[0]).norm();
  for (std::size_t i = 1; i < p.size(); ++i) CHECK((p[i] - p[i - 1]).norm() == Approx(chord).epsilon(1e-4));
  CHECK(out[0].length_mm == Approx(test::kPi * 30.0).epsilon(1e-4));
}

TEST_CASE("samples: a warp shorter than a stitch still gets one segment pair", "[passes][samples]") {
  compiler::WarpPolyline w;
  w.points = {{0, 0, 0}, {0, 0.3, 0}};
  const auto out = compiler::sample_warps({w}, 1.0);
  CHECK(out[0].segments() == 2);
  CHECK(out[0].points[1].y() == Approx(0.15));
}

TEST_CASE("samples: a polyline with one point is a bug upstream", "[passes][samples]") {
  compiler::WarpPolyline w;
  w.points = {{0, 0, 0}};
  CHECK_THROWS_AS(compiler::sample_warps({w}, 1.0), diag::InternalError);
}

TEST_CASE("samples: a warp in pieces shares its pairs by largest remainder", "[passes][samples]") {
  // Three pieces of 3 s_h each (1.5 pairs each): rounded one by one they would get 2 + 2 + 2 pairs
  // (12 segments for 9 stitches of length); the warp as a whole gets round(4.5) = 5 (one piece 1,
  // the others 2): 10 segments, within one stitch of 9.
  compiler::WarpPolyline w;
  for (int p = 0; p < 3; ++p) {
    w.piece_begin.push_back(static_cast<int>(w.points.size()));
    w.points.push_back({0, 10.0 * p, 0});
    w.points.push_back({0, 10.0 * p + 3.0, 0});
  }
  w.piece_begin.erase(w.piece_begin.begin());  // piece_begin starts with {0}
  const auto out = compiler::sample_warps({w}, 1.0);
  int on_surface = 0;
  for (char g : out[0].gap) on_surface += g == 0;
  CHECK(on_surface == 10);
  CHECK(out[0].length_mm == Approx(9.0));
  CHECK(std::abs(on_surface - out[0].length_mm / 1.0) <= 1.0);
}

TEST_CASE("samples: the extra pairs go to the pieces with the largest remainders, in that order",
          "[passes][samples]") {
  // Pieces of 2.2, 3.8 and 2.6 s_h: 1.1, 1.9 and 1.3 pairs, floors 1 + 1 + 1 = 3; the warp wants
  // round(8.6 / 2) = 4, so one extra pair, and it goes to the 3.8 piece (remainder 0.9), not to
  // the 2.6 (0.3) or the 2.2 (0.1). With 2.2, 3.8, 3.6 (want 5, two extra) the 3.8 and 3.6 pieces get them.
  auto pieces = [](std::vector<double> lengths) {
    compiler::WarpPolyline w;
    double y = 0;
    for (double l : lengths) {
      w.piece_begin.push_back(static_cast<int>(w.points.size()));
      w.points.push_back({0, y, 0});
      w.points.push_back({0, y + l, 0});
      y += l + 10.0;
    }
    w.piece_begin.erase(w.piece_begin.begin());  // piece_begin starts with {0}
    return w;
  };
  auto segments_per_piece = [](const compiler::SampledWarp& s) {
    std::vector<int> runs{0};  // segments on the surface between bridges (a bridge may take several)
    bool bridging = false;
    for (char g : s.gap) {
      if (g && !bridging) runs.push_back(0);
      if (!g) ++runs.back();
      bridging = g;
    }
    return runs;
  };
  CHECK(segments_per_piece(compiler::sample_warps({pieces({2.2, 3.8, 2.6})}, 1.0)[0]) == std::vector<int>{2, 4, 2});
  CHECK(segments_per_piece(compiler::sample_warps({pieces({2.6, 3.8, 2.2})}, 1.0)[0]) == std::vector<int>{2, 4, 2});
  CHECK(segments_per_piece(compiler::sample_warps({pieces({2.2, 3.8, 3.6})}, 1.0)[0]) == std::vector<int>{2, 4, 4});
  // Surplus taken back from the smallest remainders: five pieces of 0.4 s_h get one pair each
  // (want max(5, round(1)) = 5).
  CHECK(segments_per_piece(compiler::sample_warps({pieces({0.4, 0.4, 0.4, 0.4, 0.4})}, 1.0)[0]) ==
        std::vector<int>{2, 2, 2, 2, 2});
}

TEST_CASE("samples: a warp's pairs go where its pieces' segments are least off their length", "[passes][samples]") {
  // Pieces of 15.4 and 35.5 s_h: 7.7 and 17.75 pairs, the warp round(25.45) = 25. By largest
  // remainder the long piece takes the extra pair (7 + 18): the short piece's 14 segments are then
  // 1.1 s_h each and, each releasing one s_h, woven 10 % short (the vest front's lower armhole lip,
  // docs/predict.md "A short piece's pairs"); squared error 2 (0.7^2 / 7 + 0.25^2 / 18) = 0.147.
  // 8 + 17 puts every segment within 4.5 % (0.9625 and 1.044 s_h), squared error 0.089.
  auto two_pieces = [](double a, double b) {
    compiler::WarpPolyline w;
    w.points = {{0, 0, 0}, {0, a, 0}, {0, a + 10.0, 0}, {0, a + 10.0 + b, 0}};
    w.piece_begin = {0, 2};
    return w;
  };
  auto piece_segments = [](const compiler::SampledWarp& s) {
    std::vector<int> runs{0};
    for (std::size_t k = 0; k < s.gap.size(); ++k) {
      if (s.gap[k] && (k == 0 || !s.gap[k - 1])) runs.push_back(0);
      if (!s.gap[k]) ++runs.back();
    }
    return runs;
  };
  const auto out = compiler::sample_warps({two_pieces(15.4, 35.5)}, 1.0)[0];
  CHECK(piece_segments(out) == std::vector<int>{16, 34});
  for (std::size_t k = 0; k < out.gap.size(); ++k)
    if (!out.gap[k]) CHECK(std::abs((out.points[k + 1] - out.points[k]).norm() - 1.0) <= 0.045);
  CHECK(std::abs(50 - out.length_mm) <= 1.0);  // the warp as a whole still within one stitch
  // Where largest remainder is as good, it stays: 7.9 and 17.6 pairs -> 8 + 18; 7.6 and 17.8 ->
  // 7 + 18 (squared error 0.107, 8 + 17 0.115), though 8 + 17 has the smaller worst segment.
  CHECK(piece_segments(compiler::sample_warps({two_pieces(15.8, 35.2)}, 1.0)[0]) == std::vector<int>{16, 36});
  CHECK(piece_segments(compiler::sample_warps({two_pieces(15.2, 35.6)}, 1.0)[0]) == std::vector<int>{14, 36});
  // The vest front's warp 6 at s_h = 1.15 mm: 17.74 and 40.74 mm (7.71 and 17.71 pairs).
  CHECK(piece_segments(compiler::sample_warps({two_pieces(17.74, 40.74)}, 1.15)[0]) == std::vector<int>{16, 34});
}
