// Tests of Sec. 4.2 Steps 1-5 on tiny maps whose weaving maps and W-code were derived by hand.
#include <catch2/catch.hpp>

#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_writer.hpp"

using namespace weave::wcode;

namespace {

KnitMap knit(const std::string& text) {
  return parse_knit(std::make_shared<const weave::diag::SourceFile>("t.knit", text)).map;
}

// W as text, top row first like the .knit file: g/m/b per cell.
std::string picture(const WeavingMap& w) {
  std::string out;
  for (int i = w.rows(); i >= 1; --i) {
    for (int j = 1; j <= w.cols(); ++j) out.push_back(static_cast<char>(w.at(i, j)));
    out.push_back('\n');
  }
  return out;
}

std::string strict(const std::string& text) { return write_strict(make_program(build_weaving_map(knit(text)))); }

}  // namespace

TEST_CASE("weaving map: 1x1 map", "[weaving]") {
  // K = [>]. Step 1: W 2x2 green. Step 2: W(2,1) magenta. Step 3: row 2's last non-green is
  // column 1, so W(2,2) = magenta. Step 4: row 1 = row 2 = m m. Step 5: (1,1) and (2,2) have
  // equal parity -> green. Row 2 weaves knitting row 1 ('>' = D0); row 1 runs opposite (D1).
  WeavingMap w = build_weaving_map(knit(">\n"));
  CHECK(picture(w) == "mg\ngm\n");
  CHECK(strict(">\n") == "A\nB01\nC11\nD1\nB10\nC11\nD0\nE\n");
  CHECK(strict("<\n") == "A\nB01\nC11\nD0\nB10\nC11\nD1\nE\n");
}

TEST_CASE("weaving map: 2x2 map", "[weaving]") {
  // K rows (bottom first) '>>', '<<'. Step 2: rows 2 and 3 of W magenta in columns 1-2;
  // Step 3 extends both to column 3; Step 4: row 1 = m m m. Step 5 by parity:
  // row 1 (odd) keeps even columns: g m g; row 2 keeps odd: m g m; row 3: g m g.
  CHECK(picture(build_weaving_map(knit("<<\n>>\n"))) == "gmg\nmgm\ngmg\n");
  CHECK(strict("<<\n>>\n") == "A\nB010\nC111\nD1\nB101\nC111\nD0\nB010\nC111\nD1\nE\n");
}

TEST_CASE("weaving map: single column", "[weaving]") {
  // K = '>', '<', '>' from the bottom: W is 4x2, column 1 magenta in rows 2-4, Step 3 copies
  // it into column 2, row 1 copies row 2; parity leaves m at (1,2) (2,1) (3,2) (4,1).
  CHECK(picture(build_weaving_map(knit(">\n<\n>\n"))) == "mg\ngm\nmg\ngm\n");
  CHECK(strict(">\n<\n>\n") == "A\nB01\nC11\nD1\nB10\nC11\nD0\nB01\nC11\nD1\nB10\nC11\nD0\nE\n");
}

TEST_CASE("weaving map: gray becomes blue and Step 3 copies blue", "[weaving]") {
  // K from the bottom: '>>', '<#', '>>'. Row 3 of W is m b, and its last non-green cell is the
  // blue one in column 2, so Step 3 makes W(3,3) blue too: that warp is held (C bit 0).
  // Step 5 turns W(3,1) (odd, odd) green: B000 C100.
  WeavingMap w = build_weaving_map(knit(">>\n<#\n>>\n"));
  CHECK(picture(w) == "mgm\ngbb\nmgm\ngmg\n");
  CHECK(strict(">>\n<#\n>>\n") == "A\nB010\nC111\nD1\nB101\nC111\nD0\nB000\nC100\nD1\nB101\nC111\nD0\nE\n");
}

TEST_CASE("weaving map: white cells stay green, Step 3 does not touch row 1", "[weaving]") {
  // K from the bottom: '.>', '<<'. Row 2 of W: g m, extended into column 3: g m m.
  // Row 1 copies row 2 (no extension of its own), then parity.
  WeavingMap w = build_weaving_map(knit("<<\n.>\n"));
  CHECK(picture(w) == "gmg\nggm\ngmg\n");
  CHECK(w.shuttle(1) == 1);
  CHECK(w.shuttle(2) == 0);
  CHECK(w.shuttle(3) == 1);
  CHECK(w.stitches(1) == 1);
  CHECK(w.stitches(2) == 1);
  CHECK(w.stitches(3) == 2);
}

TEST_CASE("weaving map: an invalid knitting map is a caller bug", "[weaving]") {
  CHECK_THROWS_AS(build_weaving_map(knit(">>\n>>\n")), weave::diag::InternalError);
}

TEST_CASE("weaving map from usage: released exactly where a stitch uses the warp, lifted by parity", "[weaving][usage]") {
  // K from the bottom: '>>', '<.'. Row 1's stitches use warps 1-3; row 2's one stitch is a turn
  // triangle whose apex is warp 2, so it uses warp 1 only. Steps 1-5 would release warp 2 in
  // weaving row 3 (Step 3's copy of column 1) and float warp 3 (green outside the piece).
  const KnitMap k = knit("<.\n>>\n");
  WarpUsage u(2, 3);
  u.set(1, 1), u.set(1, 2), u.set(1, 3), u.set(2, 1);
  const WeavingMap w = build_weaving_map(k, u);
  // Row 1 copies row 2's releases with its own parity; row 3 releases warp 1 only ((3,1) odd/odd: green).
  CHECK(picture(w) == "gbb\nmgm\ngmg\n");
  CHECK(w.shuttle(2) == 0);
  CHECK(w.shuttle(3) == 1);
  CHECK(w.shuttle(1) == 1);
  CHECK(w.stitches(3) == 1);
  CHECK(woven_stitches(w) == std::vector<int>{2, 1, 1});
  CHECK(write_strict(make_program(w)) == "A\nB010\nC111\nD1\nB101\nC111\nD0\nB000\nC100\nD1\nE\n");
}

TEST_CASE("weaving map from usage: a hole inside a column's gray span is held", "[weaving][usage]") {
  // Column 1 is gray in row 2, so the literal Steps hold warp 1 there but release warp 2 (the
  // magenta of column 2); if no stitch of row 2 uses warp 2 either (a turn apex), usage holds it.
  const KnitMap k = knit(">>\n#<\n>>\n");
  WarpUsage u(3, 3);
  for (int j = 1; j <= 3; ++j) u.set(1, j), u.set(3, j);
  u.set(2, 3);
  const WeavingMap w = build_weaving_map(k, u);
  CHECK(w.at(3, 1) == Weave::blue);
  CHECK(w.at(3, 2) == Weave::blue);
  CHECK(w.at(3, 3) != Weave::blue);
  CHECK(build_weaving_map(k).at(3, 2) != Weave::blue);
  CHECK(woven_stitches(w) == std::vector<int>{2, 2, 3});
}

TEST_CASE("weaving map: a cell releases one stitch height unless given more, a held cell none", "[weaving][releases]") {
  const KnitMap k = knit("<<\n>>\n");
  WeavingMap w = build_weaving_map(k);
  CHECK(w.releases(2, 1) == 1);
  CHECK(w.row_releases(2) == 1);
  const std::vector<int> before = woven_stitches(w);
  w.set_releases(2, 1, 3);
  CHECK(w.releases(2, 1) == 3);
  CHECK(w.row_releases(2) == 3);
  CHECK(woven_stitches(w)[0] == before[0] + 2);
  CHECK(woven_stitches(w)[1] == before[1]);
  w.set(2, 1, Weave::blue);  // held: the extra releases go with it
  CHECK(w.releases(2, 1) == 0);
  w.set(2, 1, Weave::green);
  CHECK(w.releases(2, 1) == 1);
  CHECK_THROWS(w.set_releases(2, 1, 0));
  CHECK_THROWS(w.set_releases(2, 1, kMaxReleasesPerRow + 1));
  w.set(2, 2, Weave::blue);
  CHECK_THROWS(w.set_releases(2, 2, 2));
}
