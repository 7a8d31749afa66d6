// Tests of weave::exports: the WIF and the jacquard image against the W-code's rows, the draft, the page's form.
#include <catch2/catch.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <random>
#include <regex>

#include <nlohmann/json.hpp>

#include "data_path.hpp"
#include "expect.hpp"
#include "random_map.hpp"
#include "user_error.hpp"
#include "weave/exports/exports.hpp"
#include "weave/exports/jacquard.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_reader.hpp"
#include "weave/wcode/wcode_writer.hpp"

using namespace weave;
using weave::test::check_jacquard;
using weave::test::check_wif;
using weave::test::rows_from;

namespace {

wcode::Program read(const std::string& text) {
  return wcode::read_wcode(diag::SourceFile("job.wcode", text));
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A program from a random valid map, with materials, in-lays and stitch sizes as the compiler writes them.
wcode::Program random_program(std::mt19937& rng, int rows, int cols) {
  const wcode::KnitMap k = test::random_valid_map(rng, rows, cols, 0.6);
  const wcode::WeavingMap w = wcode::build_weaving_map(k);
  wcode::JobInfo job;
  job.piece = "random";
  job.machine_warps = std::max(100, w.cols());
  job.stitch_width_mm = 2;
  job.stitch_height_mm = 1.25;
  const char* names[] = {"cotton", "optical_fibre", "steel_wire"};
  for (int j = 0; j < w.cols(); ++j) job.warp_materials.push_back(names[std::uniform_int_distribution<int>(0, 2)(rng)]);
  job.weft_material = "cotton";
  for (int i = 1; i <= w.rows(); ++i) job.row_weft_length_mm.push_back(w.stitches(i) * 2.0);
  if (w.rows() > 3) job.inlays = {{1, "optical_fibre"}, {w.rows() - 1, "copper"}};
  // Through text, as a user's file is read.
  return read(wcode::write_wcode(wcode::make_program(w, job)));
}

}  // namespace

TEST_CASE("wif: liftplan, threading, holds and shuttle equal the W-code rows of random maps", "[exports][wif]") {
  std::mt19937 rng(14);
  for (int n = 0; n < 150; ++n) {
    const int rows = std::uniform_int_distribution<int>(1, 40)(rng), cols = std::uniform_int_distribution<int>(1, 30)(rng);
    const wcode::Program p = random_program(rng, rows, cols);
    const exports::Draft d = exports::draft_of(p);
    INFO("map " << n << ": " << rows << " x " << cols);
    const test::Ini ini = check_wif(exports::write_wif(d, {}), rows_from(p));
    CHECK(ini.at("PRIVATE WEAVE JOB", "Stitch Height") == "1.25");
    CHECK(ini.at("WEFT", "Spacing") == "0.125");
    CHECK(ini.at("WARP", "Spacing") == "0.2");
    if (d.pick_count() > 3) {
      CHECK(ini.at("PRIVATE WEAVE INLAY", "1") == "optical_fibre");
      CHECK(ini.at("PRIVATE WEAVE INLAY", std::to_string(d.pick_count() - 1)) == "copper");
    }
  }
}

TEST_CASE("wif: warp and weft colours come from the materials", "[exports][wif]") {
  const wcode::Program p = read(
      "@wcode version=1\n@stitch width_mm=2 height_mm=1\n@warp index=1 material=cotton\n@warp index=2 material=fibre\n"
      "@warp index=3 material=cotton\n@weft material=cotton\nA\nB010\nC111\nD1\n@weft material=copper\nB101\nC111\nD0\nE\n");
  exports::Materials m;
  m["cotton"].colour = {242, 232, 213};
  m["cotton"].diameter_mm = 0.8;
  m["fibre"].colour = {10, 20, 30};
  const test::Ini ini = check_wif(exports::write_wif(exports::draft_of(p), m), rows_from(p));
  auto colour_of = [&](const std::string& section, int i) {
    return ini.at("COLOR TABLE", ini.at(section, std::to_string(i)));
  };
  CHECK(colour_of("WARP COLORS", 1) == "242,232,213");
  CHECK(colour_of("WARP COLORS", 2) == "10,20,30");
  CHECK(colour_of("WARP COLORS", 3) == "242,232,213");
  CHECK(colour_of("WEFT COLORS", 1) == "242,232,213");
  CHECK(colour_of("WEFT COLORS", 2) != "242,232,213");  // copper: not in the table, a colour of its own
  CHECK(ini.at("WARP", "Color") == ini.at("WARP COLORS", "1"));  // the most common warp material
  CHECK(ini.at("WARP", "Thickness") == "0.08");
  CHECK(ini.at("LIFTPLAN", "1") == "2");
  CHECK(ini.at("LIFTPLAN", "2") == "1,3");
}

TEST_CASE("wif: a strict W-code without directives still makes a complete draft", "[exports][wif]") {
  for (const char* name : {"sample1", "sample2", "sample3"}) {
    const auto src = diag::SourceFile::load(test::data_path(std::string("acceptance/knit/") + name + ".wcode"));
    const wcode::Program p = wcode::read_wcode(*src);
    const exports::Draft d = exports::draft_of(p, name);
    CHECK(d.piece == name);
    const test::Ini ini = check_wif(exports::write_wif(d, {}), rows_from(p));
    CHECK(ini.at("TEXT", "Title") == name);
    CHECK(ini.at("COLOR PALETTE", "Entries") == "1");  // "no material named"
  }
}

TEST_CASE("jacquard: 1-bit, warps x picks, black = lifted, first pick at the bottom", "[exports][jacquard]") {
  std::mt19937 rng(41);
  for (int n = 0; n < 150; ++n) {
    const int rows = std::uniform_int_distribution<int>(1, 40)(rng), cols = std::uniform_int_distribution<int>(1, 30)(rng);
    const wcode::Program p = random_program(rng, rows, cols);
    INFO("map " << n << ": " << rows << " x " << cols);
    check_jacquard(exports::jacquard_png(exports::draft_of(p)), rows_from(p));
  }
  // By hand: warp 1 lifted in pick 1 only, warp 2 in pick 2 only.
  const wcode::Program p = read("A\nB10\nC11\nD0\nB01\nC11\nD1\nE\n");
  const test::Decoded d = test::decode_png(exports::jacquard_png(exports::draft_of(p)), false);
  REQUIRE(d.width == 2);
  REQUIRE(d.height == 2);
  CHECK(d.at(0, 1) == 0);    // bottom-left: pick 1, warp 1 up
  CHECK(d.at(1, 1) == 255);
  CHECK(d.at(0, 0) == 255);  // top row: pick 2
  CHECK(d.at(1, 0) == 0);
}

TEST_CASE("draft: wefts change where @weft says, in-lays follow the pick before them", "[exports][draft]") {
  const wcode::Program p = read(
      "@job piece=sample source=\"by hand\"\n@weft material=cotton\nA\n@inlay material=fibre\n@row index=1 stitches=2\n"
      "B010\nC111\nD1\n@inlay material=copper\n@inlay material=fibre\n@weft material=wool\nB100\nC110\nD0\nE\n");
  const exports::Draft d = exports::draft_of(p);
  CHECK(d.piece == "sample");
  CHECK(d.source == "by hand");
  REQUIRE(d.pick_count() == 2);
  CHECK(d.inlays_before_first == std::vector<std::string>{"fibre"});
  CHECK(d.pick(1).inlays_after == std::vector<std::string>{"copper", "fibre"});
  CHECK(d.pick(1).weft == "cotton");
  CHECK(d.pick(2).weft == "wool");
  CHECK(d.pick(1).stitches == 2);
  CHECK_FALSE(d.pick(1).short_row());
  CHECK(d.pick(2).short_row());
  CHECK(d.pick(2).shortness() == Approx(1.0 / 3.0));  // one held of three, no @row stitches
  CHECK(d.releases(3) == 1);
  const test::Ini ini = test::parse_ini(exports::write_wif(d, {}));
  CHECK(ini.at("PRIVATE WEAVE INLAY", "0") == "fibre");
  CHECK(ini.at("PRIVATE WEAVE INLAY", "1") == "copper,fibre");
  CHECK(ini.at("PRIVATE WEAVE HELD", "2") == "3");
  const wcode::WeavingMap w = d.weaving_map();
  CHECK(w.at(2, 3) == wcode::Weave::blue);
  CHECK(w.at(2, 1) == wcode::Weave::magenta);
  CHECK(w.at(1, 1) == wcode::Weave::green);
}

TEST_CASE("draft and wif: a row that repeats C releases its warps that many stitch heights (mrel11)",
          "[exports][draft][wif][releases]") {
  const wcode::Program p = read("A\nB010\nC111\nC011\nC001\nD1\nB100\nC110\nD0\nE\n");
  const exports::Draft d = exports::draft_of(p);
  REQUIRE(d.pick_count() == 2);
  CHECK(d.pick(1).release == std::vector<std::uint8_t>{1, 2, 3});
  CHECK(d.releases(3) == 3);
  CHECK(d.releases(2) == 3);
  const wcode::WeavingMap w = d.weaving_map();
  CHECK(w.releases(1, 3) == 3);
  CHECK(w.releases(1, 2) == 2);
  CHECK(w.at(1, 2) == wcode::Weave::magenta);
  CHECK(w.releases(2, 3) == 0);
  const test::Ini ini = check_wif(exports::write_wif(d, {}), rows_from(p));
  CHECK(ini.at("PRIVATE WEAVE RELEASES", "1") == "2:2,3:3");
  CHECK(ini.get("PRIVATE WEAVE RELEASES", "2") == nullptr);
  CHECK_THAT(ini.at("TEXT", "Notes"), Catch::Contains("more than one stitch height"));
  // One C a row: no such section, no note (the WIF of every compiled job so far).
  const test::Ini plain = test::parse_ini(exports::write_wif(exports::draft_of(read("A\nB01\nC11\nD0\nE\n")), {}));
  CHECK_FALSE(plain.has("PRIVATE WEAVE RELEASES"));
  CHECK(plain.get("TEXT", "Notes") == nullptr);
}

TEST_CASE("woven_layout: a held warp does not advance, and a chart keeps only its stitches", "[exports][page]") {
  const wcode::Program p = read("@stitch width_mm=2 height_mm=1\nA\nB010\nC111\nD1\nB100\nC110\nD0\nE\n");
  const exports::Draft d = exports::draft_of(p);
  const exports::Mesh3d m = exports::woven_layout(d);
  REQUIRE(m.vertex_count() == 3 * 3);
  auto y = [&](int pick, int warp) { return m.positions[static_cast<std::size_t>(3 * (pick * 3 + warp - 1) + 1)]; };
  CHECK(y(2, 1) == 2.0);
  CHECK(y(2, 3) == 1.0);  // held in pick 2
  CHECK(m.positions[3 * 2] == 4.0);  // warp 3 at x = 2 s_w
  CHECK(m.faces.size() == 4);  // pick 1: two quads; pick 2: a quad and the short row's triangle
  CHECK(m.warp_lines.size() == 3);
  wcode::KnitMap k(1, 2);
  k.set(1, 1, wcode::Cell::ltr);
  const exports::Mesh3d only = exports::woven_layout(d, &k);
  CHECK(only.faces.size() == 2);  // column 1 in both picks
}

TEST_CASE("woven_layout: a large job is drawn with every step-th warp and pick, the last ones kept", "[exports][page]") {
  std::mt19937 rng(7);
  const wcode::Program p = random_program(rng, 60, 40);
  const exports::Draft d = exports::draft_of(p);
  const exports::Mesh3d full = exports::woven_layout(d);
  CHECK(full.step == 1);
  CHECK(full.vertex_count() == d.warps * (d.pick_count() + 1));
  const exports::Mesh3d coarse = exports::woven_layout(d, nullptr, 200);
  CHECK(coarse.step > 1);
  const int nw = static_cast<int>(coarse.warp_lines.size()), np = static_cast<int>(coarse.warp_lines.front().vertices.size());
  CHECK(nw * (np - 1) <= 200 + nw + np);  // within the budget, give or take the last warp and pick
  CHECK(coarse.warp_lines.back().warp == d.warps);
  // The last vertex of a warp is where the whole job leaves it.
  for (const auto& l : coarse.warp_lines)
    CHECK(coarse.positions[static_cast<std::size_t>(3 * l.vertices.back() + 1)] == Approx(d.releases(l.warp) * 1.25));
  for (const auto& f : coarse.faces) {
    CHECK(f.pick >= 1);
    CHECK(f.pick <= d.pick_count());
  }
}

TEST_CASE("thin_for_page: a large stitch mesh keeps every step-th pick and warp, and only the vertices they use", "[exports][page]") {
  // A 100 x 60 grid of quads: warp j (1..100) and pick p (1..60), vertex (p, j) at index p * 101 + j.
  exports::Mesh3d m;
  m.on_surface = true;
  for (int p = 0; p <= 60; ++p)
    for (int j = 0; j <= 100; ++j) m.positions.insert(m.positions.end(), {1.0 * j, 1.0 * p, 0.0});
  const auto id = [](int p, int j) { return p * 101 + j; };
  for (int p = 1; p <= 60; ++p)
    for (int j = 1; j <= 100; ++j) m.faces.push_back({{id(p - 1, j - 1), id(p - 1, j), id(p, j), id(p, j - 1)}, p});
  for (int j = 1; j <= 100; ++j) {
    exports::Mesh3d::WarpLine l{j, {}};
    for (int p = 0; p <= 60; ++p) l.vertices.push_back(id(p, j));
    m.warp_lines.push_back(l);
  }
  CHECK(exports::thin_for_page(m, 6000).faces.size() == 6000);  // fits: unchanged
  const exports::Mesh3d t = exports::thin_for_page(m, 1000);
  CHECK(t.step == 6);
  CHECK(t.faces.size() == 1000);  // picks 6, 12, ..., 60
  for (const auto& f : t.faces) CHECK(f.pick % 6 == 0);
  CHECK(t.warp_lines.size() == 16);  // warps 6, 12, ..., 96
  for (const auto& l : t.warp_lines) {
    CHECK(l.warp % 6 == 0);
    CHECK(l.vertices.size() == 11);  // p = 0, 6, ..., 60
    CHECK(t.positions[static_cast<std::size_t>(3 * l.vertices.back() + 1)] == 60.0);  // the warp's end kept
  }
  // Every vertex kept is used, and each keeps its position.
  std::vector<int> uses(static_cast<std::size_t>(t.vertex_count()), 0);
  for (const auto& f : t.faces)
    for (int v : f.vertices) ++uses[static_cast<std::size_t>(v)];
  for (const auto& l : t.warp_lines)
    for (int v : l.vertices) ++uses[static_cast<std::size_t>(v)];
  CHECK(std::count(uses.begin(), uses.end(), 0) == 0);
  CHECK(t.vertex_count() == 20 * 101 + 16);  // the kept picks' two rows, and the warp lines' (p = 0) vertices
  const auto& f0 = t.faces.front();
  CHECK(t.positions[static_cast<std::size_t>(3 * f0.vertices[2])] == 1.0);      // (p 6, warp 1): x = 1
  CHECK(t.positions[static_cast<std::size_t>(3 * f0.vertices[2] + 1)] == 6.0);  // y = 6
}

TEST_CASE("page: one self-contained file with its data, pictures and plot", "[exports][page]") {
  const auto knit = wcode::load_knit(test::data_path("acceptance/knit/sample2.knit"));
  const wcode::Program p = read(wcode::write_wcode(wcode::make_program(wcode::build_weaving_map(knit.map), {})));
  exports::PageInput in;
  in.draft = exports::draft_of(p, "cap");
  in.mesh = exports::woven_layout(in.draft, &knit.map);
  in.knit_map_png = wcode::knit_map_png(knit.map);
  in.weaving_map_png = wcode::weaving_map_png(in.draft.weaving_map());
  in.materials["cotton"].colour = {1, 2, 3};
  const std::string html = exports::write_page(in);
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(html.find("Content-Security-Policy\" content=\"default-src 'none'") != std::string::npos);
  // Nothing is loaded: no element names a resource but the inline data: pictures.
  CHECK_FALSE(std::regex_search(html, std::regex(R"((src|href)\s*=\s*["']?(https?:|//|file:))", std::regex::icase)));
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("<script src") == std::string::npos);
  // Found with find, not std::regex: libstdc++'s regex recurses once per character of a
  // `[^<]*` match and overflows the stack on the page's data (seen under ASan).
  auto between = [&](std::size_t from, const std::string& open, const std::string& close) {
    const std::size_t b = from == std::string::npos ? from : html.find(open, from);
    const std::size_t e = b == std::string::npos ? b : html.find(close, b + open.size());
    REQUIRE(e != std::string::npos);
    return html.substr(b + open.size(), e - b - open.size());
  };
  const std::string json_text = between(0, "<script type=\"application/json\" id=\"weave-data\">", "</script>");
  CHECK(json_text.find('<') == std::string::npos);
  const auto data = nlohmann::json::parse(json_text);
  CHECK(data["picks"] == in.draft.pick_count());
  CHECK(data["tri_pick"].size() * 3 == data["tris"].size());
  CHECK(data["short"].size() == static_cast<std::size_t>(in.draft.pick_count()));
  CHECK(data["surface"] == false);
  // Both pictures inline, and the plot with one woven length per warp.
  CHECK(occurrences(html, "src=\"data:image/png;base64,iVBORw0KGgo") == 2);
  const std::string polyline = between(html.find("<polyline id=\"woven-length\""), "<polyline", ">");
  const std::string pts = between(html.find("<polyline id=\"woven-length\""), "points=\"", "\"");
  CHECK(polyline.find("points=\"") != std::string::npos);  // the points are the polyline's own
  CHECK(std::count(pts.begin(), pts.end(), ',') == in.draft.warps);
  CHECK(html.find("id=\"surface-length\"") == std::string::npos);  // not known for bare W-code
  CHECK(html.find("not known for this W-code") != std::string::npos);
  // The inlined libraries.
  CHECK(html.find("OrbitControls") != std::string::npos);
  CHECK(html.find("REVISION=\"111\"") != std::string::npos);
}

TEST_CASE("page: coordinates with three decimals, as std::to_chars writes them", "[exports][page]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3000, 3000);
  std::vector<double> xs{0.0, -0.0, 0.0005, 0.0015, -0.0005, 2.5e-4, -1e-9, 999999.9995, 1e6, 1e6 + 0.0005, 1e12,
                         -1e300, 1e308, 5e-324, std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()};
  for (int k = 0; k < 100000; ++k) xs.push_back(u(rng));
  for (int k = -100000; k < 100000; ++k) xs.push_back(k * 0.0005);  // halfway between two outputs, in decimal
  for (int k = 0; k < 20000; ++k) {
    const double tie = (k + 0.5) / 1000;  // the doubles on both sides of a decimal tie
    for (double x : {tie, std::nextafter(tie, 0.0), std::nextafter(tie, 1e9), -tie}) xs.push_back(x);
  }
  int differ = 0;
  for (double x : xs) {
    char a[400], b[400];
    const std::string ours(a, exports::fixed3(a, a + sizeof a, x));
    const std::string theirs(b, std::to_chars(b, b + sizeof b, x, std::chars_format::fixed, 3).ptr);
    if (ours != theirs) {
      if (++differ <= 5) {
        CAPTURE(x, ours, theirs);
        FAIL_CHECK("fixed3 and to_chars differ");
      }
    }
  }
  CHECK(differ == 0);
  char small[8];  // too short for the text: like to_chars, the end is returned
  CHECK(exports::fixed3(small, small + sizeof small, 123456.789) == small + sizeof small);
}

TEST_CASE("add_report: materials, lengths and time from a compile report, refused for another job", "[exports][page]") {
  const wcode::Program p = read("@stitch width_mm=2 height_mm=1\nA\nB01\nC11\nD1\nE\n");
  exports::PageInput in;
  in.draft = exports::draft_of(p);
  nlohmann::ordered_json report = {
      {"materials", {{"cotton", {{"color", "#102030"}, {"stiff", false}, {"diameter_mm", 0.8}}},
                     {"optical_fibre", {{"color", "#e8f4ff"}, {"stiff", true}}}}},
      {"warps", {{{"index", 1}, {"length_mm", 3.5}, {"mapped_length_mm", 3.0}}, {{"index", 2}, {"length_mm", 1.0}}}},
      {"estimated_weaving_min", 2.5}};
  exports::add_report(in, report, "r.json");
  CHECK(in.materials.at("cotton").colour == wcode::Rgb{0x10, 0x20, 0x30});
  CHECK(in.materials.at("optical_fibre").stiff);
  REQUIRE(in.lengths.size() == 2);
  CHECK(*in.lengths[0].surface_mm == 3.5);
  CHECK(in.lengths[0].woven_mm == 3.0);
  CHECK(in.lengths[1].woven_mm == 1.0);  // no mapped length: its releases x s_h
  CHECK(in.minutes == 2.5);
  report["warps"].push_back({{"index", 3}});
  CHECK_THAT(test::user_error([&] { exports::add_report(in, report, "r.json"); }),
             Catch::Contains("r.json: error: not a compile report of this W-code: it lists 3 warps, the W-code has 2"));
  CHECK_THAT(test::user_error([&] { exports::add_report(in, nlohmann::ordered_json::array(), "r.json"); }),
             Catch::Contains("not a JSON object"));
}

TEST_CASE("page: with source = auto, its screened planes over the sphere of directions, the chosen one ringed",
          "[exports][page]") {
  const wcode::Program p = read("@stitch width_mm=2 height_mm=1\nA\nB01\nC11\nD1\nE\n");
  exports::PageInput in;
  in.draft = exports::draft_of(p);
  in.mesh = exports::woven_layout(in.draft);
  CHECK(exports::write_page(in).find("Source candidates") == std::string::npos);  // a given source: no such section
  nlohmann::ordered_json report = {
      {"source",
       {{"kind", "plane"}, {"recipe", "plane(normal = [1, 0, 0], point = [0, 0, 0] mm)"}, {"normal", {1, 0, 0}},
        {"screened_planes",
         {{{"normal", {1, 0, 0}}, {"total", 2.0}, {"fits", true}},
          {{"normal", {0, 0, -1}}, {"total", 9.0}, {"fits", true}},  // drawn as +z: the disk's centre
          {{"normal", {0, 1, 0}}, {"total", 0.0}, {"fits", false}}}}}}};
  exports::add_report(in, report, "r.json");
  REQUIRE(in.source_planes.size() == 3);
  CHECK(in.chosen_normal == std::array<double, 3>{1, 0, 0});
  CHECK_FALSE(in.source_planes[2].fits);
  const std::string html = exports::write_page(in);
  CHECK(html.find("<h2>Source candidates</h2>") != std::string::npos);
  CHECK(html.find("screened 3 planes") != std::string::npos);
  CHECK(occurrences(html, "<circle class=\"plane\"") == 3);
  // The best that fits green, the worst red, one that does not fit grey; +x on the rim's right,
  // -z at the centre (360 px square, rim radius 156), the chosen plane ringed where +x is.
  CHECK(html.find("cx=\"336.0\" cy=\"180.0\" r=\"4\" fill=\"#1a9850\"") != std::string::npos);
  CHECK(html.find("cx=\"180.0\" cy=\"180.0\" r=\"4\" fill=\"#d73027\"") != std::string::npos);
  CHECK(html.find("cx=\"180.0\" cy=\"24.0\" r=\"4\" fill=\"#bbbbbb\"") != std::string::npos);
  CHECK(html.find("<circle id=\"chosen-source\" cx=\"336.0\" cy=\"180.0\"") != std::string::npos);
  CHECK(html.find("<code>plane(normal = [1, 0, 0], point = [0, 0, 0] mm)</code>") != std::string::npos);
  // A report whose planes are not a list of normals is refused.
  report["source"]["screened_planes"].push_back({{"normal", {1, 2}}});
  CHECK_THAT(test::user_error([&] { exports::add_report(in, report, "r.json"); }),
             Catch::Contains("screened plane 4 has no normal of three numbers"));
  report["source"]["screened_planes"] = "many";
  CHECK_THAT(test::user_error([&] { exports::add_report(in, report, "r.json"); }),
             Catch::Contains("`source.screened_planes` is not a list"));
}
