// Tests of the map pictures (decoded back with libpng) and of atomic file output.
#include <catch2/catch.hpp>

#include <png.h>
#include <sys/stat.h>

#include <filesystem>

#include "png_raster.hpp"
#include "random_map.hpp"
#include "test_files.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/lengths_plot.hpp"
#include "weave/wcode/map_image.hpp"
#include "weave/wcode/strain_plot.hpp"

using namespace weave::wcode;
using namespace weave::diag;
namespace fs = std::filesystem;

namespace {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> px;
  Rgb at(int x, int y) const {
    std::size_t o = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    return {px[o], px[o + 1], px[o + 2]};
  }
};

// The stored colour type and bit depth, from the header.
std::pair<int, int> png_format(const std::string& bytes) {
  REQUIRE(bytes.size() > 26);
  return {static_cast<unsigned char>(bytes[25]), static_cast<unsigned char>(bytes[24])};
}

Image decode(const std::string& bytes) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()));
  img.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.px.resize(PNG_IMAGE_SIZE(img));
  REQUIRE(png_image_finish_read(&img, nullptr, out.px.data(), 0, nullptr));
  return out;
}

KnitMap knit(const std::string& text) {
  return parse_knit(std::make_shared<const weave::diag::SourceFile>("t.knit", text)).map;
}

// Centre pixel of cell (row, col) in a picture of `rows` rows drawn at 8 px per cell, offset (x0, y0).
Rgb cell(const Image& im, int rows, int row, int col, int x0 = 0, int y0 = 0) {
  return im.at(x0 + (col - 1) * 8 + 4, y0 + (rows - row) * 8 + 4);
}

}  // namespace

TEST_CASE("map image: knitting map cells in the paper's colours, row 1 at the bottom", "[png]") {
  // From the top: '<<', '>#', '.<' (drawing does not need a valid map).
  KnitMap k = knit("<<\n>#\n.<\n");
  Image im = decode(knit_map_png(k));
  CHECK(im.width == 2 * 8 + 1);
  CHECK(im.height == 3 * 8 + 1);
  CHECK(cell(im, 3, 1, 1) == colour(Cell::white));
  CHECK(cell(im, 3, 1, 2) == colour(Cell::rtl));
  CHECK(cell(im, 3, 2, 1) == colour(Cell::ltr));
  CHECK(cell(im, 3, 2, 2) == colour(Cell::gray));
  CHECK(cell(im, 3, 3, 1) == colour(Cell::rtl));
  CHECK(im.at(0, 0) == kGridColour);
  CHECK(im.at(8, 5) == kGridColour);
  CHECK(colour(Cell::ltr) == Rgb{255, 215, 0});
}

TEST_CASE("map image: weaving map and the side-by-side picture", "[png]") {
  KnitMap k = knit(">>\n<#\n>>\n");
  WeavingMap w = build_weaving_map(k);  // rows from the top: mgm gbb mgm gmg
  Image im = decode(weaving_map_png(w));
  CHECK(im.width == 3 * 8 + 1);
  CHECK(im.height == 4 * 8 + 1);
  CHECK(cell(im, 4, 1, 1) == colour(Weave::green));
  CHECK(cell(im, 4, 1, 2) == colour(Weave::magenta));
  CHECK(cell(im, 4, 3, 2) == colour(Weave::blue));
  CHECK(cell(im, 4, 3, 3) == colour(Weave::blue));
  CHECK(cell(im, 4, 4, 1) == colour(Weave::magenta));

  Image both = decode(maps_png(k, w));
  // Margin 8, knitting map 17 px wide, gap 16, weaving map 25 px wide, margin 8; bottoms aligned.
  CHECK(both.width == 8 + 17 + 16 + 25 + 8);
  CHECK(both.height == 8 + 33 + 8);
  const int bottom = 8 + 33;
  CHECK(both.at(8 + 4, bottom - 4) == colour(Cell::ltr));                     // K(1,1)
  CHECK(both.at(8 + 17 + 16 + 8 + 4, bottom - 4) == colour(Weave::magenta));  // W(1,2)
  CHECK(both.at(8 + 4, 8 + 4) == Rgb{255, 255, 255});                         // above the shorter knitting map
}

TEST_CASE("map image: a cell that releases more than one stitch height is drawn darker (mrel11)", "[png][releases]") {
  WeavingMap w = build_weaving_map(knit(">>\n<#\n>>\n"));  // rows from the top: mgm gbb mgm gmg
  w.set_releases(3, 1, 2);                                 // row 3 from the bottom: green, two s_h
  w.set_releases(4, 1, 3);                                 // the top row: magenta, three s_h
  Image im = decode(weaving_map_png(w));
  CHECK(cell(im, 4, 3, 1) == colour(Weave::green, 2));
  CHECK(cell(im, 4, 4, 1) == colour(Weave::magenta, 3));
  CHECK(cell(im, 4, 3, 2) == colour(Weave::blue));     // held: as before
  CHECK(cell(im, 4, 4, 2) == colour(Weave::green));    // one s_h: as before
  CHECK(colour(Weave::green, 2) != colour(Weave::green));
  CHECK(colour(Weave::magenta, 1) == colour(Weave::magenta));
}

TEST_CASE("map image: large maps shrink their cells", "[png]") {
  KnitMap k(2, 3000, Cell::ltr);
  ImageOptions opt;
  opt.max_side = 4000;
  Image im = decode(knit_map_png(k, opt));
  CHECK(im.width <= 4000);
  CHECK(im.width >= 3000);
}

TEST_CASE("map image: every pixel of a map picture, grid and cells", "[png]") {
  KnitMap k = knit("<<.>\n>#.<\n.<>#\n");
  const std::string png = knit_map_png(k);
  CHECK(png_format(png) == std::pair{PNG_COLOR_TYPE_PALETTE, 4});  // five colours: 4 bits a pixel
  Image im = decode(png);
  REQUIRE(im.width == 4 * 8 + 1);
  REQUIRE(im.height == 3 * 8 + 1);
  int wrong = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const Rgb want = x % 8 == 0 || y % 8 == 0 ? kGridColour : colour(k.at(3 - y / 8, x / 8 + 1));
      if (!(im.at(x, y) == want)) ++wrong;
    }
  CHECK(wrong == 0);
}

TEST_CASE("map image: a downscaled pixel shows the last of its cells", "[png]") {
  std::mt19937 rng(7);
  KnitMap k = weave::test::random_valid_map(rng, 40, 2100);
  ImageOptions opt;
  opt.max_side = 1000;  // over 2000 columns: 3 per pixel, 1 pixel per cell, no grid
  const WeavingMap w = build_weaving_map(k);
  Image im = decode(weaving_map_png(w, opt));
  REQUIRE(w.cols() > 2000);
  REQUIRE(w.cols() <= 3000);
  REQUIRE(im.width == (w.cols() + 2) / 3);
  REQUIRE(im.height == (w.rows() + 2) / 3);
  int wrong = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const int i = std::min(w.rows(), (im.height - y) * 3);
      if (!(im.at(x, y) == colour(w.at(i, std::min(w.cols(), (x + 1) * 3))))) ++wrong;
    }
  CHECK(wrong == 0);
}

// A raster of `colours` colours in stripes and rectangles, encoded and decoded again.
void check_raster(int colours, int type, int depth) {
  CAPTURE(colours);
  const int w = 37, h = 23;  // rows that end inside a byte at 1, 2 and 4 bits
  Raster r(w, h);
  std::vector<Rgb> want(static_cast<std::size_t>(w * h), Rgb{255, 255, 255});
  auto paint = [&](int x0, int y0, int pw, int ph, Rgb c) {
    r.fill(x0, y0, pw, ph, c);
    for (int y = std::max(0, y0); y < std::min(h, y0 + ph); ++y)
      for (int x = std::max(0, x0); x < std::min(w, x0 + pw); ++x) want[static_cast<std::size_t>(y * w + x)] = c;
  };
  // White is the first colour, black the last; the others are distinct.
  for (int c = 1; c + 1 < colours; ++c)
    paint(c % w, c / w % h, 1 + c % 5, 1 + c % 3,
          Rgb{static_cast<std::uint8_t>(c % 251), static_cast<std::uint8_t>(c / 251), 7});
  paint(-3, 20, 9, 9, Rgb{0, 0, 0});  // clipped at the left and the bottom
  if (colours == 2) {  // white and black only: repeat a row into the next ones
    r.repeat_row(0, w, 20, 5);
    for (int y = 21; y < h; ++y)
      for (int x = 0; x < w; ++x) want[static_cast<std::size_t>(y * w + x)] = want[static_cast<std::size_t>(20 * w + x)];
  }
  const std::string png = encode_png(r);
  CHECK(png_format(png) == std::pair{type, depth});
  Image im = decode(png);
  REQUIRE(im.width == w);
  REQUIRE(im.height == h);
  int wrong = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!(im.at(x, y) == want[static_cast<std::size_t>(y * w + x)]) || !(r.at(x, y) == im.at(x, y))) ++wrong;
  CHECK(wrong == 0);
}

TEST_CASE("map image: a raster is encoded with the fewest bits its colours need", "[png]") {
  {
    const Raster blank(3, 2);  // white only: a palette of one colour
    const std::string png = encode_png(blank);
    CHECK(png_format(png) == std::pair{PNG_COLOR_TYPE_PALETTE, 1});
    Image im = decode(png);
    CHECK(im.at(0, 0) == Rgb{255, 255, 255});
    CHECK(im.at(2, 1) == Rgb{255, 255, 255});
  }
  check_raster(2, PNG_COLOR_TYPE_PALETTE, 1);
  check_raster(4, PNG_COLOR_TYPE_PALETTE, 2);
  check_raster(16, PNG_COLOR_TYPE_PALETTE, 4);
  check_raster(17, PNG_COLOR_TYPE_PALETTE, 8);
  check_raster(256, PNG_COLOR_TYPE_PALETTE, 8);
  check_raster(257, PNG_COLOR_TYPE_RGB, 8);  // past a palette: RGB, every pixel kept
  check_raster(600, PNG_COLOR_TYPE_RGB, 8);
}

TEST_CASE("map image: rows like the one above and rows that differ only in their last pixel decode as drawn", "[png]") {
  // Tall cells give runs of equal rows (copied when packed, not packed again); a row that differs
  // from the one above only in its last pixel must be packed anew. Every bit depth and RGB.
  for (int colours : {2, 4, 16, 200, 300}) {
    CAPTURE(colours);
    const int w = 45, h = 60;
    Raster r(w, h);
    std::vector<Rgb> want(static_cast<std::size_t>(w * h), Rgb{255, 255, 255});
    auto paint = [&](int x0, int y0, int pw, int ph, Rgb c) {
      r.fill(x0, y0, pw, ph, c);
      for (int y = y0; y < y0 + ph; ++y)
        for (int x = x0; x < x0 + pw; ++x) want[static_cast<std::size_t>(y * w + x)] = c;
    };
    for (int c = 1; c < colours; ++c)
      paint((c * 7) % (w - 5), (c * 5) % (h - 8), 5, 8, Rgb{static_cast<std::uint8_t>(c % 256), static_cast<std::uint8_t>(c / 256), 3});
    for (int y = 1; y < h; y += 3) paint(w - 1, y, 1, 1, Rgb{0, 0, 0});  // the last pixel of every third row
    const std::string png = encode_png(r);
    // One IDAT between the header (and palette) and IEND.
    CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    CHECK(png.find("IDAT") != std::string::npos);
    CHECK(png.find("IDAT", png.find("IDAT") + 4) == std::string::npos);
    CHECK(png.compare(png.size() - 8, 4, "IEND") == 0);
    Image im = decode(png);  // libpng checks every chunk's CRC and the zlib stream's adler32
    REQUIRE(im.width == w);
    REQUIRE(im.height == h);
    int wrong = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (!(im.at(x, y) == want[static_cast<std::size_t>(y * w + x)])) ++wrong;
    CHECK(wrong == 0);
  }
}

TEST_CASE("atomic file: writes, replaces, keeps modes and links, and never leaves a temp file", "[atomic]") {
  weave::test::Scratch s;
  using weave::test::slurp;
  const fs::path f = s.dir / "out.wcode";
  write_file_atomic(f.string(), "one\n");
  CHECK(slurp(f) == "one\n");
  ::chmod(f.c_str(), 0600);
  write_file_atomic(f.string(), "two\n");
  CHECK(slurp(f) == "two\n");
  CHECK((fs::status(f).permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write));
  fs::create_symlink("out.wcode", s.dir / "link.wcode");
  write_file_atomic((s.dir / "link.wcode").string(), "three\n");
  CHECK(fs::is_symlink(s.dir / "link.wcode"));
  CHECK(slurp(f) == "three\n");
  CHECK(s.entries() == 2);

  CHECK_THROWS_AS(write_file_atomic(s.dir.string(), "x"), weave::diag::UserError);
  CHECK_THROWS_AS(write_file_atomic((s.dir / "no" / "such.wcode").string(), "x"), weave::diag::UserError);
  try {
    write_file_atomic((s.dir / "no" / "such.wcode").string(), "x");
  } catch (const weave::diag::UserError& e) {
    CHECK_THAT(format(e.diagnostics().items()[0]),
               Catch::EndsWith("such.wcode: error: cannot write file: No such file or directory\n"));
  }
  CHECK(s.entries() == 2);

  // The reason comes with a fix.
  try {
    write_file_atomic((s.dir / "no" / "such.wcode").string(), "x");
  } catch (const weave::diag::UserError& e) {
    REQUIRE(e.diagnostics().items().size() == 2);
    CHECK_THAT(e.diagnostics().items()[1].message, Catch::EndsWith("/no does not exist; create it first"));
  }

  // Devices are written in place, never replaced.
  write_file_atomic("/dev/null", "discarded");
  CHECK(fs::is_character_file("/dev/null"));
}

TEST_CASE("atomic file: a set of outputs is all or nothing", "[atomic]") {
  weave::test::Scratch s;
  using weave::test::slurp;
  {
    OutputFiles out(true);
    out.stage((s.dir / "new" / "deep" / "a.txt").string(), "a");
    out.stage((s.dir / "b.txt").string(), "b");
    CHECK(!fs::exists(s.dir / "b.txt"));  // staged, not yet in place
  }  // never committed: temporaries and the folders it made are gone
  CHECK(s.entries() == 0);
  {
    OutputFiles out(true);
    out.stage((s.dir / "new" / "a.txt").string(), "a");
    CHECK_THROWS_AS(out.stage((s.dir / "new" / "a.txt").string(), "again"), weave::diag::UserError);
    out.stage((s.dir / "b.txt").string(), "b");
    out.commit();
  }
  CHECK(slurp(s.dir / "new" / "a.txt") == "a");
  CHECK(slurp(s.dir / "b.txt") == "b");
  CHECK(s.entries() == 2);
  {
    OutputFiles out(false);  // without create_folders a missing folder is an error
    CHECK_THROWS_AS(out.stage((s.dir / "none" / "c.txt").string(), "c"), weave::diag::UserError);
  }
  CHECK(!fs::exists(s.dir / "none"));
}

namespace {
// Pixels darker than mid grey in the rectangle [x0, x1) x [y0, y1): the plots' black text.
int dark(const Image& im, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(im.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(im.width, x1); ++x) {
      const Rgb c = im.at(x, y);
      n += c.r + c.g + c.b < 3 * 100;
    }
  return n;
}
}  // namespace

TEST_CASE("lengths plot: axis labels with their units beside the ticks", "[png]") {
  std::vector<WarpLength> warps;
  for (int j = 0; j < 30; ++j) warps.push_back({40.0 + j, 40.0 + j + (j % 3 - 1) * 1.0});
  const Image im = decode(lengths_png(warps, 1.0));
  // The layout of lengths_plot.cpp: top 30, panels of 360 and 160 px 36 apart, 46 px below; left margin 60.
  const int low_top = 30 + 360 + 36, below = low_top + 160;
  REQUIRE(im.height == below + 46);
  CHECK(dark(im, 0, 30, 18, 30 + 360) > 40);          // "length (mm)" up the top panel's left edge
  CHECK(dark(im, 0, low_top, 18, below) > 30);        // "stitches" up the lower panel's
  CHECK(dark(im, 60, below + 26, im.width, below + 40) > 20);  // "warp" under the warp numbers
  CHECK(dark(im, 60, 10, im.width, 26) > 100);        // the top panel's title
  CHECK(dark(im, 60, low_top - 18, im.width, low_top - 4) > 100);  // the lower panel's
}

TEST_CASE("strain map: picks coloured on the strain scale, row 1 at the bottom, a colour bar and labelled axes", "[png]") {
  const int rows = 10, warps = 20;
  std::vector<double> s(static_cast<std::size_t>(rows * warps));
  for (int r = 1; r <= rows; ++r)
    for (int w = 1; w <= warps; ++w) s[static_cast<std::size_t>((r - 1) * warps + w - 1)] = r <= 5 ? 0.0 : r == 6 ? 4.0 : 30.0;
  s[0] = -1;  // row 1, warp 1: no pick there
  const StrainScale scale;  // top 8 %
  const Image im = decode(strain_png(rows, warps, s, scale));
  // The layout of strain_plot.cpp: cells of 8 px (1000 / 20, at most 8) from (56, 30).
  auto at = [&](int row, int w) { return im.at(56 + (w - 1) * 8 + 4, 30 + (rows - row) * 8 + 4); };
  CHECK(at(1, 1) == Rgb{215, 215, 215});
  CHECK(at(1, 2) == Rgb{0x2b, 0x6c, 0xb0});  // 0 %: the scale's low end
  CHECK(at(3, 17) == Rgb{0x2b, 0x6c, 0xb0});
  CHECK(at(6, 9) == Rgb{255, 255, 255});     // half the top
  CHECK(at(8, 20) == Rgb{0xd6, 0x2a, 0x21});  // at and above the top
  // The colour bar: red at its top, blue at its bottom (160 px: the grid is shorter).
  const int bx = 56 + 8 * warps + 24 + 8;
  CHECK(im.at(bx, 30) == Rgb{0xd6, 0x2a, 0x21});
  CHECK(im.at(bx, 30 + 159) == Rgb{0x2b, 0x6c, 0xb0});
  // "row" up the left edge, "warp" under the warp numbers, the % labels right of the bar.
  CHECK(dark(im, 0, 30, 14, 30 + 80) > 15);
  CHECK(dark(im, 56, 30 + 80 + 24, 56 + 8 * warps, 30 + 80 + 38) > 15);
  CHECK(dark(im, bx + 14, 30, im.width, 30 + 160) > 40);
}
