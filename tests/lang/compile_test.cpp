// `weave compile` tests: chart pieces end to end, the report, examples through the front end, and the CLI on the corpus.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/core.h>

#include "corpus.hpp"
#include "data_path.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_writer.hpp"
#include "weave/wcode/weaving_map.hpp"
#include "slurp.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {
using weave::test::slurp;

std::string strict_lines(const std::string& wcode) {
  std::istringstream in(wcode);
  std::string line, out;
  while (std::getline(in, line))
    if (!line.empty() && line[0] >= 'A' && line[0] <= 'E') out += line + "\n";
  return out;
}

// knit2wcode's strict W-code of a chart, through the W-code core directly.
std::string knit2wcode_strict(const std::string& knit) {
  wcode::KnitFile k = wcode::load_knit(knit);
  wcode::require_valid(k);
  return wcode::write_strict(wcode::make_program(wcode::build_weaving_map(k.map)));
}

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("weave_lang_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

struct Run {
  int code = 0;
  std::string err;
};

Run run_weave(const std::string& args) {
  fs::path err = scratch("stderr.txt");
  std::string cmd = test::weave_exe() + " " + args + " >/dev/null 2>" + err.string();
  int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err.string());
  fs::remove(err);
  return r;
}
}  // namespace

TEST_CASE("compile: a chart piece's W-code equals knit2wcode of its chart", "[compile]") {
  fs::path out = scratch("chart");
  pipeline::CompileOptions o;
  o.output_dir = out.string();
  auto r = pipeline::compile(lang::load_recipe(test::source_path("examples/chart.weave")), o);
  REQUIRE(r.pieces.size() == 1);
  const auto& files = r.pieces[0].files;
  REQUIRE(files.size() == 7);  // .wcode .knit .report.json .png, and the exports .wif .jacquard.png .html
  for (const auto& f : files) CHECK(fs::is_regular_file(f));
  CHECK(files[4] == (out / "chart.wif").string());
  CHECK(files[6] == (out / "chart.html").string());
  const std::string wcode = slurp((out / "chart.wcode").string());
  CHECK(strict_lines(wcode) == knit2wcode_strict(test::source_path("examples/chart.knit")));
  CHECK(wcode.find("@warp index=10 material=edge_steel") != std::string::npos);
  CHECK(wcode.find("@weft material=conductive_copper") != std::string::npos);
  CHECK(wcode.find("@inlay material=optical_fibre") != std::string::npos);
  CHECK(wcode.find("@timing ") != std::string::npos);
  // The chart written back reads as the same map.
  CHECK(wcode::load_knit((out / "chart.knit").string()).map == wcode::load_knit(test::source_path("examples/chart.knit")).map);
  CHECK(slurp((out / "chart.png").string()).substr(1, 3) == "PNG");
  fs::remove_all(out);
}

TEST_CASE("compile: contents holds each file's bytes, as written, and without writing", "[compile]") {
  fs::path out = scratch("contents");
  pipeline::CompileOptions o;
  o.output_dir = out.string();
  const lang::Recipe recipe = lang::load_recipe(test::source_path("examples/chart.weave"));
  const auto written = pipeline::compile(recipe, o).pieces.at(0);
  REQUIRE(written.contents.size() == written.files.size());
  for (std::size_t k = 0; k < written.files.size(); ++k) {
    INFO(written.files[k]);
    CHECK(written.contents[k] == slurp(written.files[k]));
  }
  fs::remove_all(out);
  const auto in_memory = pipeline::compile(recipe, o, /*write=*/false).pieces.at(0);
  CHECK(!fs::exists(out));
  REQUIRE(in_memory.contents.size() == written.contents.size());
  CHECK(in_memory.contents[0] == written.contents[0]);  // .wcode (the report and page carry timings)
  CHECK(in_memory.contents[1] == written.contents[1]);  // .knit
}

TEST_CASE("compile: the report lists warps, materials, weft and in-lays", "[compile][report]") {
  lang::Recipe recipe = lang::load_recipe(test::source_path("examples/chart.weave"));
  auto r = pipeline::compile(recipe, {}, /*write=*/false);
  const auto& j = r.pieces.at(0).report;
  const wcode::KnitMap k = wcode::load_knit(test::source_path("examples/chart.knit")).map;
  CHECK(j["piece"] == "chart");
  CHECK(j["warp_threads"] == k.cols() + 1);
  CHECK(j["weft_rows"] == k.rows() + 1);
  CHECK(j["stitch"]["width_mm"] == 2.0);
  CHECK(j["stitch"]["height_mm"] == 1.0);
  REQUIRE(j["warps"].size() == static_cast<std::size_t>(k.cols() + 1));
  const int center = j["center_warp"];
  for (const auto& w : j["warps"]) {
    const int i = w["index"];
    CHECK(w["distance_mm"] == Approx((i - center) * 2.0));
    CHECK(w["length_mm"] == Approx(w["stitches"].get<int>() * 1.0));
    // Woven stitches are the releases while the warp bounds a stitch; the beam also pays out floats.
    CHECK(w["stitches"].get<int>() <= w["released"].get<int>());
    CHECK(w["released_mm"] == Approx(w["released"].get<int>() * 1.0));
    CHECK(w["material"] == ((i == 1 || i == 10 || i == 19) ? "edge_steel" : "cotton"));
  }
  CHECK(j["weft"]["material"] == "conductive_copper");
  CHECK(j["weft"]["row_lengths_mm"].size() == static_cast<std::size_t>(k.rows() + 1));
  REQUIRE(j["inlays"].size() == 1);
  CHECK(j["inlays"][0]["after_row"] == 12);
  CHECK(j["materials"]["conductive_copper"]["resistance_ohm_per_m"] == 0.06);
  CHECK(j["timings_ms"].contains("weaving_map"));
  CHECK(j["machine"]["name"] == "prototype");
  CHECK(j["estimated_weaving_min"].get<double>() > 0);
}

TEST_CASE("compile: every example compiles", "[compile][examples]") {
  int count = 0;
  for (const auto& e : fs::directory_iterator(test::source_path("examples"))) {
    if (e.path().extension() != ".weave") continue;
    INFO(e.path().string());
    ++count;
    try {
      lang::Recipe r = lang::load_recipe(e.path().string());
      CHECK_FALSE(r.pieces.empty());
      CHECK_FALSE(r.warnings.has_errors());
      pipeline::compile(r, {}, false);  // charts and surfaces alike compile fully
    } catch (const diag::UserError& err) {
      FAIL(err.diagnostics().str());
    }
  }
  CHECK(count >= 9);
}

TEST_CASE("compile: --piece picks one piece and refuses an unknown one", "[compile]") {
  lang::Recipe recipe = lang::load_recipe(test::data_path("lang/good/core.weave"));
  pipeline::CompileOptions o;
  o.piece = "chart";
  CHECK(pipeline::compile(recipe, o, false).pieces.size() == 1);
  o.piece = "chrat";
  CHECK_THROWS_WITH(pipeline::compile(recipe, o, false), Catch::Contains("did you mean `chart`?"));
}

TEST_CASE("compile: the CLI writes the outputs and matches knit2wcode", "[compile][cli]") {
  fs::path out = scratch("cli");
  Run r = run_weave("compile --no-predict " + test::source_path("examples/chart.weave") + " -o " + out.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  fs::path strict = scratch("strict.wcode");
  REQUIRE(run_weave("knit2wcode --strict " + test::source_path("examples/chart.knit") + " -o " + strict.string()).code == 0);
  CHECK(strict_lines(slurp((out / "chart.wcode").string())) == slurp(strict.string()));
  fs::remove_all(out);
  fs::remove(strict);
}

TEST_CASE("compile: the CLI refuses every corpus recipe with exit 1 at the right place", "[compile][cli][corpus]") {
  const std::string dir = test::data_path("lang/bad");
  fs::path out = scratch("corpus_out");
  for (const auto& c : test::load_corpus(dir)) {
    INFO(c.name);
    Run r = run_weave("compile --no-predict " + c.weave + " -o " + out.string());
    CHECK(r.code == 1);
    REQUIRE_FALSE(c.expected.empty());
    std::string first = r.err.substr(0, r.err.find('\n'));
    const std::string prefix = dir + "/";
    for (std::size_t at; (at = first.find(prefix)) != std::string::npos;) first.replace(at, prefix.size(), "");
    for (std::size_t at; (at = first.find(std::string(WEAVE_SOURCE_ROOT) + "/")) != std::string::npos;)
      first.replace(at, std::string(WEAVE_SOURCE_ROOT).size() + 1, "<root>/");
    CHECK(first == c.expected.front());
  }
  CHECK_FALSE(fs::exists(out));  // nothing is written when a recipe is refused
}

TEST_CASE("compile: bad usage and unreadable recipes", "[compile][cli]") {
  CHECK(run_weave("compile").code == 2);
  Run r = run_weave("compile /nonexistent/x.weave");
  CHECK(r.code == 1);
  CHECK(r.err.find("/nonexistent/x.weave: error: cannot read recipe: it does not exist") == 0);
  r = run_weave("compile --no-predict " + test::source_path("examples"));
  CHECK(r.code == 1);
  CHECK(r.err.find("examples: error: this is a folder, not a .weave recipe") != std::string::npos);
}

TEST_CASE("compile: a surface piece becomes the geometry job the recipe says", "[compile][surface]") {
  lang::Recipe r = lang::analyze_text(test::source_path("examples/inline.weave"),
                                      "import \"materials\"\nmachine wide : prototype {\n  warps = 150\n}\n"
                                      "piece v {\n  machine = wide\n"
                                      "  surface = mesh(\"meshes/mannequin_front.obj\", units = cm, scale = 0.65)\n"
                                      "  source = plane(normal = [0, 0, 1], point = [1, 2, 3] cm)\n"
                                      "  stitch = 2 mm by 1.5 mm\n  dart from [1, 2, 3] to boundary\n"
                                      "  dart from [0, 0, 0] to [1, 1, 1] cm\n  warp = cotton\n  weft = cotton\n}\n");
  const lang::Piece& p = r.pieces.at(0);
  pipeline::CompileOptions o;
  o.debug_dir = "dbg";
  geom::SurfaceJob job = pipeline::surface_job(p, o.debug_dir, o.dump_after);
  CHECK(job.piece == "v");
  CHECK(job.surface.kind == geom::SurfaceKind::mesh_file);
  CHECK(job.surface.path == test::source_path("examples/meshes/mannequin_front.obj"));
  CHECK(job.surface.mm_per_unit == Approx(6.5));
  CHECK(job.surface.where.line == 7);
  CHECK(job.source.kind == geom::SourceKind::plane);
  CHECK(job.source.normal == geom::Point3{0, 0, 1});
  CHECK(job.source.point == geom::Point3{10, 20, 30});
  REQUIRE(job.darts.size() == 2);
  CHECK(job.darts[0].to_boundary);
  CHECK(job.darts[1].to == geom::Point3{10, 10, 10});
  CHECK_FALSE(job.auto_darts);
  CHECK(job.stitch_width_mm == 2);
  CHECK(job.stitch_height_mm == 1.5);
  CHECK(r.machine_of(p).warps == 150);  // checked against the warps by pipeline::fit_isocurves
  // The machine's largest stitch height bounds a float's releases a row; without a machine, none.
  CHECK_FALSE(job.stitch_height_max_mm.has_value());
  CHECK(pipeline::surface_job(p, "", "", &r.machine_of(p)).stitch_height_max_mm == 4.0);  // wide's, the prototype's
  CHECK(job.debug_dir == "dbg");

  lang::Recipe h = lang::load_recipe(test::source_path("examples/triple_peak.weave"));
  geom::SurfaceJob tp = pipeline::surface_job(h.pieces.at(0));
  CHECK(tp.auto_darts);
  CHECK(h.machine_of(h.pieces.at(0)).warps == 100);
  lang::Recipe d = lang::load_recipe(test::source_path("examples/hemisphere.weave"));
  geom::SurfaceJob dome = pipeline::surface_job(d.pieces.at(0));
  CHECK(dome.surface.kind == geom::SurfaceKind::hemisphere);
  CHECK(dome.surface.params.at("radius") == 46);
  CHECK(dome.stitch_height_mm == Approx(1.04));
}

TEST_CASE("compile: the paper's hemisphere weaves in about 140 minutes on the prototype", "[compile][surface][timing]") {
  lang::Recipe r = lang::load_recipe(test::source_path("examples/hemisphere.weave"));
  pipeline::CompileOptions o;
  o.piece = "dome";
  auto out = pipeline::compile(r, o, /*write=*/false);
  const auto& j = out.pieces.at(0).report;
  // Table 1: 138 weft rows x 72 warps; Table 2: 140 min with a cotton weft.
  CHECK(j["weft_rows"].get<int>() == Approx(139).margin(5));
  CHECK(j["warp_threads"].get<int>() == Approx(72).margin(3));
  CHECK(j["estimated_weaving_min"].get<double>() == Approx(140).margin(6));
  // The fibres sit every 7 warps on both sides of the centre warp, which lies on the source.
  const int center = j["center_warp"];
  CHECK(std::fabs(j["warps"][center - 1]["distance_mm"].get<double>()) < 1.0);
  for (const auto& w : j["warps"]) {
    const int i = w["index"];
    CHECK(w["material"] == ((i - center) % 7 == 0 ? "optical_fibre" : "cotton"));
  }
  REQUIRE(j["inlays"].size() == 2);
  CHECK(j["inlays"][1]["after_row"] == 80);
}

TEST_CASE("compile: later-stage errors show their source line and caret", "[compile][diag]") {
  // Held only in memory (the file does not exist): the line must come from the text the
  // front end loaded, not from re-reading the disk.
  const std::string name = test::data_path("lang/bad/in_memory_only.weave");
  const std::string text =
      "import \"materials\"\n"
      "piece p {\n"
      "  knitmap = \"charts/ok.knit\"\n"
      "  stitch = 2 mm by 1 mm\n"
      "  warp = cotton\n"
      "  warp[3, 50] = steel_wire\n"
      "  weft = cotton\n"
      "}\n";
  lang::Recipe r = lang::analyze_text(name, text);
  try {
    pipeline::compile(r, {}, false);
    FAIL("warp 50 of a 19-warp chart was accepted");
  } catch (const diag::UserError& e) {
    const std::string out = e.diagnostics().str();
    CHECK(out == name + ":6:11: error: warp 50 does not exist: piece `p` has 19 warp threads, so a selector can name "
                        "warps 1 to 19\n"
                        "    warp[3, 50] = steel_wire\n"
                        "            ^\n");
  }

  // An error from the geometry layer (an interior minimum of the distance) gets its line too.
  const std::string surface =
      "import \"materials\"\n"
      "piece p {\n"
      "  surface = hemisphere(radius = 20 mm)\n"
      "  source = point(at = [0, 0, 20])\n"
      "  stitch = 2 mm by 1 mm\n"
      "  warp = cotton\n"
      "  weft = cotton\n"
      "}\n";
  lang::Recipe s = lang::analyze_text(name, surface);
  try {
    pipeline::compile(s, {}, false);
    FAIL("a point source at the pole was accepted");
  } catch (const diag::UserError& e) {
    REQUIRE_FALSE(e.diagnostics().items().empty());
    const diag::Diagnostic& d = e.diagnostics().items().front();
    CHECK(d.where.file == name);
    CHECK(d.where.line > 0);
    CHECK(d.snippet == std::string(diag::SourceFile(name, surface).line(d.where.line)));
    CHECK_THAT(diag::format(d), Catch::Contains("\n  " + d.snippet + "\n") && Catch::Contains("^\n"));
  }
}

TEST_CASE("compile: source = auto reports its choice, and pinning the printed text gives the same map", "[compile][surface][source]") {
  const std::string dir = test::source_path("examples");
  auto recipe_with = [&](const std::string& source) {
    return lang::analyze_text(dir + "/auto_source.weave",
                              "import \"materials\"\npiece dome {\n  surface = hemisphere(radius = 30 mm)\n  source = " + source +
                                  "\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n");
  };
  auto chosen = pipeline::compile(recipe_with("auto(planes)"), {}, /*write=*/false);
  const auto& j = chosen.pieces.at(0).report;
  REQUIRE(j.contains("source"));
  CHECK(j["source"]["kind"] == "plane");
  CHECK(j["source"]["chosen"] == true);
  CHECK(j["source"]["normal"].size() == 3);
  CHECK(j["source"]["score"]["exact"] == true);
  CHECK(j["source"]["family"] == "planes");
  REQUIRE(j["source_candidates"].size() == 5);
  for (const auto& c : j["source_candidates"]) CHECK(c["kind"] == "plane");
  CHECK(j["darts"]["count"] == 0);
  CHECK(j["stats"].contains("stitch_distortion"));
  CHECK(j["timings_ms"].contains("choose_source"));
  bool noted = false;
  for (const auto& d : chosen.warnings.items()) noted = noted || d.message.rfind("source = auto chose ", 0) == 0;
  CHECK(noted);
  auto pinned = pipeline::compile(recipe_with(j["source"]["recipe"].get<std::string>()), {}, /*write=*/false);
  const auto& p = pinned.pieces.at(0).report;
  CHECK(p["source"]["chosen"] == false);
  CHECK(!p.contains("source_candidates"));
  CHECK(p["source"]["recipe"] == j["source"]["recipe"]);
  CHECK(p["warp_threads"] == j["warp_threads"]);
  CHECK(p["weft_rows"] == j["weft_rows"]);
  CHECK(p["warps"] == j["warps"]);
}

TEST_CASE("compile: --dump-after choose_source writes the ranked candidates of source = auto", "[compile][cli][dump][source]") {
  const fs::path dir = scratch("auto_dump");
  fs::create_directories(dir);
  const std::string recipe = (dir / "auto.weave").string();
  {
    std::ofstream(recipe, std::ios::binary) << "import \"materials\"\npiece dome {\n  surface = hemisphere(radius = 30 mm)\n"
                                               "  source = auto(planes)\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n";
  }
  const fs::path dbg = dir / "dbg";
  fs::create_directories(dbg);
  Run r = run_weave("compile --no-predict " + recipe + " -q -o " + (dir / "out").string() + " --dump-after choose_source --debug-dir " + dbg.string());
  REQUIRE(r.code == 0);
  const std::string csv = slurp((dbg / "dome.source_candidates.csv").string());
  CHECK_THAT(csv, Catch::StartsWith("rank,family,source,fits,why_not,total,warps,rows,darts"));
  CHECK_THAT(csv, Catch::Contains("\n1,planes,\"plane(normal = ["));
  const auto report = nlohmann::json::parse(slurp((dir / "out" / "dome.report.json").string()));
  const int rows = static_cast<int>(std::count(csv.begin(), csv.end(), '\n')) - 1;  // every ranked candidate
  CHECK(rows >= 5);
  CHECK(rows <= report["source"]["screened"].get<int>());
}

TEST_CASE("compile: one job gets one time estimate from compile, check and run", "[compile][timing]") {
  const fs::path dir = scratch("one_estimate");
  REQUIRE(run_weave("compile --no-predict " + test::source_path("examples/hemisphere.weave") + " -o " + dir.string()).code == 0);
  const auto compiled = nlohmann::json::parse(slurp((dir / "dome.report.json").string()));
  const std::string wcode = (dir / "dome.wcode").string();
  CHECK_THAT(slurp(wcode), Catch::Contains("@timing init_ms=31000 lift_ms=8500"));
  const std::string run_report = (dir / "run.json").string();
  REQUIRE(run_weave("run " + wcode + " --backend sim --yes -q --report " + run_report).code == 0);
  const auto ran = nlohmann::json::parse(slurp(run_report));
  CHECK(ran["machine"] == compiled["machine"]["name"]);
  CHECK(ran["estimated_minutes"].get<double>() == Approx(compiled["estimated_weaving_min"].get<double>()).margin(1e-6));
  // `weave check` prints the same estimate (one decimal).
  const std::string out = (dir / "check.txt").string();
  REQUIRE(std::system((test::weave_exe() + " check " + wcode + " >" + out + " 2>&1").c_str()) == 0);
  CHECK_THAT(slurp(out), Catch::Contains(fmt::format("estimated {:.1f} min", compiled["estimated_weaving_min"].get<double>())));
  // A W-code whose @timing says a slower machine is estimated with that machine at check and run.
  std::string slow = slurp(wcode);
  const auto at = slow.find("lift_ms=8500");
  REQUIRE(at != std::string::npos);
  slow.replace(at, 12, "lift_ms=9500");
  const std::string slow_path = (dir / "slow.wcode").string();
  { std::ofstream(slow_path, std::ios::binary) << slow; }
  REQUIRE(run_weave("run " + slow_path + " --backend sim --yes -q --report " + run_report).code == 0);
  const double rows = compiled["weft_rows"].get<double>();
  CHECK(nlohmann::json::parse(slurp(run_report))["estimated_minutes"].get<double>() ==
        Approx(compiled["estimated_weaving_min"].get<double>() + rows / 60.0).margin(1e-6));
}

TEST_CASE("compile: --dump-after refuses an unknown pass up front and dumps only into --debug-dir", "[compile][cli][dump]") {
  const std::string recipe = test::source_path("examples/hemisphere.weave");
  const fs::path out = scratch("dump_out");
  Run r = run_weave("compile --no-predict " + recipe + " -o " + out.string() + " --dump-after stiches --debug-dir " + out.string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("no pass `stiches`") && Catch::Contains("isocurves, samples, strips, knitmap"));
  CHECK_FALSE(fs::exists(out));  // refused before anything ran or was written
  r = run_weave("compile --no-predict " + recipe + " -o " + out.string() + " --dump-after knitmap");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("needs --debug-dir"));
  CHECK_FALSE(fs::exists(out));
  const fs::path dbg = scratch("dump_dbg");
  fs::create_directories(dbg);
  for (const char* pass : {"isocurves", "knitmap"}) {
    r = run_weave("compile --no-predict " + recipe + " --piece dome -o " + out.string() + " --dump-after " + pass + " --debug-dir " +
                  dbg.string());
    CHECK(r.code == 0);
  }
  CHECK(fs::exists(dbg / "dome.isocurves.ply"));
  CHECK(fs::exists(dbg / "dome.knit"));
}

TEST_CASE("compile: a mesh too large for the machine's rows is refused right after it is read", "[compile][surface][fit]") {
  // The analyzer cannot size a mesh (it reads no meshes): the pipeline's fit stage does, as soon
  // as the mesh is read and before the geodesic field, at the stitch height, with the message the
  // analyzer gives a parametric surface.
  const std::string name = test::source_path("examples/inline.weave");
  lang::Recipe r = lang::analyze_text(name,
                                      "import \"materials\"\nmachine fine : prototype {\n  stitch_height_min = 0.001 mm\n}\n"
                                      "piece v {\n  machine = fine\n"
                                      "  surface = mesh(\"meshes/mannequin_front.obj\", units = cm, scale = 0.65)\n"
                                      "  stitch = 2 mm by 0.002 mm\n  warp = cotton\n  weft = cotton\n}\n");
  const fs::path dbg = scratch("mesh_rows_dbg");
  fs::create_directories(dbg);
  pipeline::CompileOptions o;
  o.debug_dir = dbg.string();
  o.dump_after = "field";
  try {
    pipeline::compile(r, o, false);
    FAIL("a 0.002 mm stitch height on the mannequin was accepted");
  } catch (const diag::UserError& e) {
    const std::string out = e.diagnostics().str();
    const std::string head = name + ":8:20: error: stitch height 0.002 mm would need about ";
    REQUIRE(out.rfind(head, 0) == 0);
    const double rows = std::stod(out.substr(head.size()));
    CHECK(rows > 4000);
    CHECK_THAT(out, Catch::Contains(" rows for this surface; machine `fine` weaves at most 4000 (use a larger stitch height)"));
  }
  CHECK_FALSE(fs::exists(dbg / "v.field.ply"));  // refused before the geodesic field ran
}
