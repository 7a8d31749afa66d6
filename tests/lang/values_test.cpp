// Values in recipes (issue 15): in-lay rows, source points, binary recipes, every docs example compiling, example comments true.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <sstream>

#include "data_path.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"
#include "slurp.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {

using weave::test::slurp;

// The recipe's diagnostics when it is refused by the front end or the compiler ("" = compiled).
std::string refusal(const std::string& name, const std::string& text, lang::LoadOptions load = {}) {
  try {
    const lang::Recipe r = lang::analyze_text(name, text, load);
    pipeline::CompileOptions o;
    pipeline::compile(r, o, false);
    return "";
  } catch (const diag::UserError& e) {
    return e.diagnostics().str();
  }
}

std::size_t count_of(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

const std::string kChart = test::source_path("examples/chart.weave");

std::string chart_piece(const std::string& inlays) {
  return "import \"materials\"\npiece p {\n  knitmap = \"chart.knit\"\n  stitch = 2 mm by 1 mm\n  warp = cotton\n"
         "  weft = cotton\n" + inlays + "}\n";
}

}  // namespace

TEST_CASE("values: an in-lay row given twice is a located error, never two @inlay lines", "[lang][values]") {
  const std::string err = refusal(kChart, chart_piece("  inlay cotton after rows 3, 3\n"));
  CHECK_THAT(err, Catch::Contains("chart.weave:7:30: error: in-lay `cotton` after row 3 is already given at line 7"));
  // The same row in two statements too; another material after the same row is a second thread.
  CHECK_THAT(refusal(kChart, chart_piece("  inlay cotton after rows 3\n  inlay cotton after rows 2..4\n")),
             Catch::Contains("chart.weave:8:30: error: in-lay `cotton` after row 3"));
  CHECK(refusal(kChart, chart_piece("  inlay cotton after rows 3\n  inlay optical_fibre after rows 3\n")).empty());
}

TEST_CASE("values: every impossible in-lay row is reported, a range in one message", "[lang][values]") {
  // chart.knit has 25 weft rows: in-lays can follow rows 1 to 24.
  const std::string err = refusal(kChart, chart_piece("  inlay cotton after rows 20..30, 40, 90\n"));
  CHECK(count_of(err, ": error: ") == 3);
  CHECK_THAT(err, Catch::Contains("in-lays after weft rows 25 to 30 are impossible: piece `p` has 25 weft rows"));
  CHECK_THAT(err, Catch::Contains(":7:35: error: an in-lay after weft row 40 is impossible"));
  CHECK_THAT(err, Catch::Contains(":7:39: error: an in-lay after weft row 90 is impossible"));
  CHECK_THAT(err, Catch::Contains("so it can follow weft rows 1 to 24"));
}

TEST_CASE("values: a source point off the surface is an error naming the distance and the nearest point", "[lang][values]") {
  const std::string piece = "import \"materials\"\npiece d {\n  surface = hemisphere(radius = 46 mm)\n  source = SOURCE\n"
                            "  stitch = 2 mm by 1.04 mm\n  warp = cotton\n  weft = cotton\n}\n";
  auto with = [&](const std::string& source) {
    return std::regex_replace(piece, std::regex("SOURCE"), source);
  };
  const std::string name = test::source_path("examples/point.weave");
  const std::string far = refusal(name, with("point(at = [1e6, 0, 0])"));
  CHECK_THAT(far, Catch::Contains("point.weave:4:12: error: source point [1000000.0, 0.0, 0.0] mm is 999954 mm from the "
                                  "surface (the nearest surface point is [46.0,"));
  CHECK_THAT(far, Catch::Contains("a source point must lie on the surface, within"));
  // 6 mm inside the pole is refused too (the tolerance is about 2 mm here); a point on the
  // surface (its rim) compiles.
  CHECK_THAT(refusal(name, with("point(at = [0, 0, 40])")),
             Catch::Contains("source point [0.0, 0.0, 40.0] mm is 6 mm from the surface (the nearest surface point is "
                             "[0.0, 0.0, 46.0] mm); a source point must lie on the surface, within 2.11 mm"));
  CHECK(refusal(name, with("point(at = [46, 0, 0])")).empty());
  CHECK_THAT(refusal(name, with("boundary(from = [46, 0, 0], to = [0, 460, 0])")),
             Catch::Contains("source boundary point `to` [0.0, 460.0, 0.0] mm is"));
}

TEST_CASE("values: a binary recipe is summarised, never echoed raw", "[lang][values]") {
  std::string bytes;
  for (int i = 0; i < 300; ++i) bytes.push_back(static_cast<char>((i * 37 + 11) % 256));
  bytes[0] = '\x1b';
  const std::string err = refusal("bin.weave", bytes);
  REQUIRE_FALSE(err.empty());
  CHECK_THAT(err, Catch::Contains("bytes of binary data, not shown: this is not a text file"));
  CHECK(err.find('\x1b') == std::string::npos);
  // A mostly textual line keeps its text, with the control bytes escaped.
  const std::string esc = refusal("esc.weave", "piece p {\n  warp = \x1b[31mred\n}\n");
  CHECK_THAT(esc, Catch::Contains("  warp = \\x1b[31mred"));
  CHECK(esc.find('\x1b') == std::string::npos);
}

// docs/language.md: every ```weave example that has a piece compiles (the analysis alone is
// docs_test.cpp's); relative paths resolve from docs/.
TEST_CASE("values: every docs/language.md example with a piece compiles", "[lang][values][docs]") {
  std::istringstream in(slurp(test::source_path("docs/language.md")));
  std::string line, text;
  bool inside = false;
  int start = 0, compiled = 0;
  for (int no = 1; std::getline(in, line); ++no) {
    if (!inside && line == "```weave") {
      inside = true;
      start = no + 1;
      text.clear();
    } else if (inside && line == "```") {
      inside = false;
      INFO("docs/language.md example at line " << start << ":\n" << text);
      lang::LoadOptions o;
      o.prelude = text.rfind("# without the prelude\n", 0) != 0;
      lang::Recipe r;
      try {
        r = lang::analyze_text(test::source_path("docs/example.weave"), text, o);
      } catch (const diag::UserError& e) {
        FAIL(e.diagnostics().str());
      }
      if (r.pieces.empty()) continue;
      try {
        pipeline::compile(r, pipeline::CompileOptions{}, false);
        ++compiled;
      } catch (const diag::UserError& e) {
        FAIL(e.diagnostics().str());
      }
    } else if (inside) {
      text += line + "\n";
    }
  }
  CHECK(compiled >= 10);
}

// Every example comment that states what the recipe compiles to ("compiles to R rows x W
// warps", or "W warps x R weft rows") says what it really compiles to.
TEST_CASE("values: example comments state the real row and warp counts", "[lang][values][examples]") {
  const std::regex rows_first(R"(compiles to (\d+) (?:weft )?rows x (\d+) warp)");
  const std::regex warps_first(R"(compiles to (\d+) warps x (\d+) weft rows)");
  int checked = 0;
  for (const auto& dir : {"examples", "examples/table1"})
    for (const auto& e : fs::directory_iterator(test::source_path(dir))) {
      if (e.path().extension() != ".weave") continue;
      const std::string text = slurp(e.path().string());
      std::smatch m;
      int rows = 0, warps = 0;
      if (std::regex_search(text, m, rows_first)) {
        rows = std::stoi(m[1]);
        warps = std::stoi(m[2]);
      } else if (std::regex_search(text, m, warps_first)) {
        warps = std::stoi(m[1]);
        rows = std::stoi(m[2]);
      } else {
        continue;
      }
      INFO(e.path().string());
      pipeline::CompileOptions counts_only;
      counts_only.predict = false;  // the counts come before the prediction, which would only slow this down
      const pipeline::CompileResult r = pipeline::compile(lang::load_recipe(e.path().string()), counts_only, false);
      REQUIRE_FALSE(r.pieces.empty());
      CHECK(r.pieces.front().weft_rows == rows);
      CHECK(r.pieces.front().warp_threads == warps);
      ++checked;
    }
  CHECK(checked >= 14);
}

// The reed fixes the stitch width: the hint names what the recipe can change instead.
TEST_CASE("values: a piece too wide for the machine gets a hint the user can act on", "[lang][values]") {
  const std::string err = refusal(test::source_path("examples/wide.weave"),
                                  "import \"materials\"\npiece w {\n  surface = plate(width = 300 mm, height = 20 mm)\n"
                                  "  source = plane(normal = [1, 0, 0], point = [0, 0, 0])\n  stitch = 2 mm by 1 mm\n"
                                  "  warp = cotton\n  weft = cotton\n}\n");
  CHECK_THAT(err, Catch::Contains("piece `w` needs 149 warp threads (distance -148 to 148 mm at 2 mm stitch width) but "
                                  "machine `prototype` has 100; the reed fixes the stitch width at 2 mm, so make the "
                                  "surface smaller (about 67 % of its size), turn the source"));
  CHECK_THAT(err, Catch::Contains("`machine wide : prototype { warps = 149 }`"));
  CHECK(err.find("wider stitch") == std::string::npos);
}
