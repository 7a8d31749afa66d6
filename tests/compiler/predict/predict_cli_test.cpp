// End-to-end tests of `weave predict` and of `weave compile`'s prediction: outputs and exit codes.
#include <cmath>
#include <fstream>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "../../runtime/process.hpp"
#include "../../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "slurp.hpp"

using namespace weave;
using test::ProcessResult;
using test::TempDir;
using test::run_weave;

namespace {

// A small dome recipe, dir/dome.weave, with `more` (definitions) before the piece.
void write_dome(const TempDir& dir, const std::string& more = "") {
  std::ofstream(dir.file("dome.weave")) << "import \"materials\"\nmachine prototype\n" << more << "piece dome {\n"
                                           "  surface = hemisphere(radius = 16 mm)\n"
                                           "  source  = plane(normal = [1, 0, 0], point = [0, 0, 0])\n"
                                           "  stitch  = 2 mm by 1.04 mm\n  warp = cotton\n  weft = cotton\n}\n";
}

// The dome compiled into `dir`: with the prediction as `weave compile` does by default, or with
// `flag` ("--no-predict", "--predict") added.
void compile_dome(const TempDir& dir, const std::string& flag = "") {
  write_dome(dir);
  std::vector<std::string> args{"compile", dir.file("dome.weave"), "-o", dir.file("out"), "-q"};
  if (!flag.empty()) args.push_back(flag);
  const ProcessResult r = run_weave(dir, args);
  INFO(r.out + r.err);
  REQUIRE(r.exit_code == 0);
}

}  // namespace

TEST_CASE("weave predict: a recipe target prints the figures, --json the document, -o the PLY", "[predict][cli]") {
  TempDir dir("predict");
  compile_dome(dir, "--no-predict");
  const ProcessResult r = run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("dome.weave"), "--json",
                                          "-o", dir.file("pred.ply")});
  INFO(r.out + r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"strain_pct", "coverage_mm", "free_mm", "warnings"}) CHECK(j.contains(key));
  for (const char* key : {"mean", "p95", "max", "within_1mm"}) CHECK(j["coverage_mm"].contains(key));
  CHECK(j["coverage_mm"]["p95"].get<double>() < 1.0);
  CHECK(test::slurp(dir.file("pred.ply")).rfind("ply\nformat ascii 1.0\n", 0) == 0);
  // Where the worst strain and the worst coverage sit, in the document and in the summary.
  CHECK(j["worst"]["strain"]["strain_pct"].get<double>() == j["strain_pct"]["max"].get<double>());
  CHECK(j["worst"]["coverage"]["mm"].get<double>() == j["coverage_mm"]["max"].get<double>());
  CHECK(j["worst"]["coverage"]["pick"]["row"].get<int>() >= 1);
  const double laid = j["worst"]["strain"]["laid_mm"].get<double>(), rest = j["worst"]["strain"]["rest_mm"].get<double>();
  CHECK(std::fabs(100.0 * std::fabs(laid / rest - 1.0) - j["worst"]["strain"]["strain_pct"].get<double>()) < 1e-6);
  const ProcessResult text = run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("dome.weave")});
  INFO(text.out + text.err);
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Catch::Contains(": worst strain ") && Catch::Contains(", beside the pick of row "));
  CHECK_THAT(text.out, Catch::Contains(fmt::format(" % ({}: laid {:.2f} of {:.2f} mm) in ", laid < rest ? "slack" : "stretched", laid, rest)));
}

TEST_CASE("weave predict: a missing or unreadable target exits 1 with a located message", "[predict][cli]") {
  TempDir dir("predict");
  compile_dome(dir, "--no-predict");
  ProcessResult r = run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("nope.obj")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out + r.err, Catch::Contains(dir.file("nope.obj")) && Catch::Contains("error:"));
  std::ofstream(dir.file("bad.obj")) << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  r = run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("bad.obj")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out + r.err, Catch::Contains("bad.obj:3:"));
  std::ofstream(dir.file("flat.obj")) << "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n";
  r = run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("flat.obj")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out + r.err, Catch::Contains("flat.obj: error: --target: the mesh has no triangle of positive area"));
  r = run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("dome.weave") + ":cap"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out + r.err, Catch::Contains("no piece `cap`"));
  std::ofstream(dir.file("strict.wcode")) << "A\nB01\nC11\nD0\nE\n";
  r = run_weave(dir, {"predict", dir.file("strict.wcode"), "--target", dir.file("dome.weave")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out + r.err, Catch::Contains("strict.wcode:1:") && Catch::Contains("@stitch"));
}

TEST_CASE("weave predict: a fabric with nothing strained and no area says so, it names no row 0 or warp 0", "[predict][cli][worst]") {
  // One row across two warps: one weft segment laid at its rest, no cell, so nothing to cover with.
  TempDir dir("predict");
  std::ofstream(dir.file("plane.obj")) << "v -50 -50 0\nv 50 -50 0\nv 50 50 0\nv -50 50 0\nf 1 2 3\nf 1 3 4\n";
  std::ofstream(dir.file("one_row.wcode")) << "@stitch width_mm=2 height_mm=1\nA\n@row index=1 length_mm=2\nB01\nC11\nD0\nE\n";
  const ProcessResult r = run_weave(dir, {"predict", dir.file("one_row.wcode"), "--target", dir.file("plane.obj")});
  INFO(r.out + r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, !Catch::Contains("row 0") && !Catch::Contains("warp 0"));
  CHECK_THAT(r.out, Catch::Contains("no segment is strained") && Catch::Contains("no coverage: the fabric has no area"));
  // The first line gives no coverage figures that read as a perfect fit.
  CHECK_THAT(r.out, !Catch::Contains("coverage mean 0.00 mm"));
}

TEST_CASE("weave predict: a missing --target is bad usage (exit 2)", "[predict][cli]") {
  TempDir dir("predict");
  const ProcessResult r = run_weave(dir, {"predict", dir.file("x.wcode")});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out + r.err, Catch::Contains("--target"));
}

TEST_CASE("weave predict: --fit-edge pulls the dome's rim to its form's edge, a negative weight is bad usage", "[predict][cli][edge]") {
  TempDir dir("predict");
  compile_dome(dir, "--no-predict");
  auto figures = [&](const std::string& weight) {
    const ProcessResult r = run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("dome.weave"), "--json",
                                            "--fit-edge", weight});
    INFO(r.out + r.err);
    REQUIRE(r.exit_code == 0);
    return nlohmann::json::parse(r.out);
  };
  const auto loose = figures("0"), fitted = figures("0.1");
  // The rim's pull changes the lay (its energy gains the fitting's term), deterministically.
  CHECK(fitted["solver"]["energy"].get<double>() != loose["solver"]["energy"].get<double>());
  CHECK(figures("0.1")["solver"]["energy"].get<double>() == fitted["solver"]["energy"].get<double>());
  CHECK(run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file("dome.weave"), "--fit-edge", "-1"}).exit_code == 2);
}

TEST_CASE("weave predict: --fit-edge on a closed form warns that there is no boundary to fit to", "[predict][cli][edge]") {
  TempDir dir("predict");
  compile_dome(dir, "--no-predict");
  // An octahedron around the dome (closed: every edge borders two triangles), and the same with its
  // lower half left out (open: its equator is a boundary).
  const char* vertices = "v 20 0 0\nv -20 0 0\nv 0 20 0\nv 0 -20 0\nv 0 0 20\nv 0 0 -20\n";
  const char* upper = "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\n";
  std::ofstream(dir.file("closed.obj")) << vertices << upper << "f 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
  std::ofstream(dir.file("open.obj")) << vertices << upper;
  auto predict = [&](const char* target, const char* weight) {
    const ProcessResult r =
        run_weave(dir, {"predict", dir.file("out/dome.wcode"), "--target", dir.file(target), "--iterations", "5", "--fit-edge", weight});
    INFO(r.out + r.err);
    REQUIRE(r.exit_code == 0);
    return r.err;
  };
  CHECK_THAT(predict("closed.obj", "0.1"),
             Catch::Contains(dir.file("closed.obj") + ": warning: --fit-edge 0.1: the form is closed") &&
                 Catch::Contains("no boundary to fit the fabric's edge to"));
  CHECK_THAT(predict("open.obj", "0.1"), !Catch::Contains("the form is closed"));
  CHECK_THAT(predict("closed.obj", "0"), !Catch::Contains("the form is closed"));
}

TEST_CASE("weave predict: --rests-from-start says on stderr and in the document that it is a diagnosis, an unknown one is bad usage",
          "[predict][cli][rests]") {
  TempDir dir("predict");
  compile_dome(dir, "--no-predict");
  auto predict = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"predict", dir.file("out/dome.wcode"), "--target", dir.file("dome.weave"), "--json", "--iterations", "5"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_weave(dir, args);
  };
  const ProcessResult all = predict({"--rests-from-start", "all"});
  INFO(all.out + all.err);
  REQUIRE(all.exit_code == 0);
  CHECK_THAT(all.err, Catch::Contains(": note: --rests-from-start all: those rests are the distances between their picks at the "
                                      "start (the compiler's stitches), not the W-code's"));
  CHECK(nlohmann::json::parse(all.out)["rests_from_start"] == "all");
  const ProcessResult none = predict({});
  REQUIRE(none.exit_code == 0);
  CHECK_THAT(none.err, !Catch::Contains("--rests-from-start"));
  const auto j = nlohmann::json::parse(none.out);
  CHECK_FALSE(j.contains("rests_from_start"));
  // The dome's own rests from its surface strain it less than its W-code does.
  CHECK(nlohmann::json::parse(all.out)["strain_pct"]["p95"].get<double>() < j["strain_pct"]["p95"].get<double>());
  CHECK(predict({"--rests-from-start", "surface"}).exit_code == 2);
  // The dome has no float to clip; the document says how many were left out.
  const ProcessResult clipped = predict({"--clip-floats"});
  REQUIRE(clipped.exit_code == 0);
  CHECK(nlohmann::json::parse(clipped.out)["floats_clipped"] == 0);
  // stderr says so too, as for the rests (the summary line alone looked like the W-code's prediction).
  CHECK_THAT(clipped.err, Catch::Contains(": note: --clip-floats: 0 floats left out of the fabric, as if cut after weaving"));
  CHECK_THAT(none.err, !Catch::Contains("--clip-floats"));
}

TEST_CASE("weave predict: --rests-from-start with a mesh target is bad usage, not strains of 1e17 %", "[predict][cli][rests]") {
  // A mesh target's start is the map's grid moved onto the form: picks that land on one point had rests
  // of 0 and the figures were 1e16-1e19 % (exit 0). The diagnosis needs the compiler's stitches.
  TempDir dir("predict");
  compile_dome(dir, "--no-predict");
  std::ofstream(dir.file("open.obj")) << "v 20 0 0\nv -20 0 0\nv 0 20 0\nv 0 -20 0\nv 0 0 20\n"
                                         "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\n";
  auto predict = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"predict", dir.file("out/dome.wcode"), "--target", dir.file("open.obj"), "--json", "--iterations", "5"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_weave(dir, args);
  };
  for (const char* which : {"floats", "warp", "weft", "all"}) {
    const ProcessResult r = predict({"--rests-from-start", which});
    INFO(which << ": " << r.out + r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains(std::string("--rests-from-start ") + which + " needs the compiler's stitches as the start") &&
                          Catch::Contains("--target RECIPE.weave[:PIECE]"));
  }
  // The W-code's own rests on the same mesh, and --clip-floats, still predict.
  CHECK(predict({}).exit_code == 0);
  CHECK(predict({"--rests-from-start", "none"}).exit_code == 0);
  CHECK(predict({"--clip-floats"}).exit_code == 0);
}

TEST_CASE("weave predict: a number option that is NaN is bad usage (exit 2), not a silent threshold", "[predict][cli]") {
  // CLI11's ranges let `nan` through; before the check --warn-strain nan named every warp.
  TempDir dir("predict");
  for (const char* option : {"--warn-strain", "--gradient-tol", "--shear-lock", "--fit-edge"}) {
    INFO(option);
    const ProcessResult r = run_weave(dir, {"predict", dir.file("x.wcode"), "--target", dir.file("x.obj"), option, "nan"});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out + r.err, Catch::Contains(option) && Catch::Contains("must be a finite number, got `nan`"));
  }
}

TEST_CASE("weave compile: predicts by default (the report's prediction, .predicted.ply, .strain.png), --no-predict writes none",
          "[predict][cli]") {
  TempDir dir("predict");
  compile_dome(dir);
  const auto report = nlohmann::json::parse(test::slurp(dir.file("out/dome.report.json")));
  REQUIRE(report.contains("prediction"));
  CHECK(report["prediction"]["fits_better_than_flat"] == true);
  CHECK_FALSE(report.contains("prediction_error"));
  CHECK(report["timings_ms"].contains("predict"));
  CHECK(test::slurp(dir.file("out/dome.predicted.ply")).rfind("ply\n", 0) == 0);
  CHECK(test::slurp(dir.file("out/dome.strain.png")).rfind("\x89PNG", 0) == 0);
  CHECK_THAT(test::slurp(dir.file("out/dome.html")), Catch::Contains("id=\"predicted-view\""));
  TempDir skip("no-predict");
  compile_dome(skip, "--no-predict");
  CHECK_FALSE(nlohmann::json::parse(test::slurp(skip.file("out/dome.report.json"))).contains("prediction"));
  CHECK_FALSE(std::ifstream(skip.file("out/dome.predicted.ply")).good());
  CHECK_FALSE(std::ifstream(skip.file("out/dome.strain.png")).good());
  CHECK(std::ifstream(skip.file("out/dome.wcode")).good());
  const std::string page = test::slurp(skip.file("out/dome.html"));
  CHECK_THAT(page, !Catch::Contains("id=\"predicted-view\""));
  CHECK_THAT(page, Catch::Contains("<p class=\"note\" id=\"prediction-none\">Not run for this compile (weave compile --no-predict"));
}

namespace {

// How many times `what` stands in `text`.
std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// Every warning and note of a weave-compile-1 document stands once on `err` (`weave compile --json`'s
// stderr); how many the document has.
int each_warning_once(const nlohmann::json& doc, const std::string& err) {
  int n = 0;
  for (const auto& d : doc["diagnostics"]) {
    if (d["severity"] != "warning" && d["severity"] != "note") continue;
    INFO(d.dump());
    CHECK(occurrences(err, d["message"].get<std::string>()) == 1);
    ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("weave compile: an internal error in the prediction writes the other outputs and exits 3, --json prints its "
          "document and each warning once (tidy12)",
          "[predict][cli][internal]") {
  TempDir dir("predict-bug");
  write_dome(dir, "material spare : cotton {\n}\n");  // a warning: `spare` is never used
  // The test hook (docs/testing.md) makes dome's prediction break as a bug would.
  const std::vector<std::string> bug{"WEAVE_TEST_PREDICTION_BUG=dome"};
  const std::string said = "piece dome: the shape prediction failed: an internal error, a bug in weave (please report "
                           "it with the recipe): WEAVE_TEST_PREDICTION_BUG";
  const ProcessResult r = run_weave(dir, {"compile", dir.file("dome.weave"), "-o", dir.file("out")}, "", bug);
  INFO(r.out + r.err);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.err, Catch::Contains("weave: " + said) && Catch::Contains("the W-code and the other outputs are written"));
  CHECK_THAT(r.out, Catch::StartsWith("dome: ") && Catch::Contains(" -> " + dir.file("out/dome.wcode")));
  CHECK_FALSE(test::slurp(dir.file("out/dome.wcode")).empty());
  const auto report = nlohmann::json::parse(test::slurp(dir.file("out/dome.report.json")));
  CHECK_THAT(report["prediction"]["error"].get<std::string>(), Catch::Contains("WEAVE_TEST_PREDICTION_BUG"));
  CHECK_FALSE(std::ifstream(dir.file("out/dome.predicted.ply")).good());

  const ProcessResult j = run_weave(dir, {"compile", dir.file("dome.weave"), "-o", dir.file("json"), "--json"}, "", bug);
  INFO(j.out + j.err);
  CHECK(j.exit_code == 3);
  const auto doc = nlohmann::json::parse(j.out);
  CHECK(doc["format"] == "weave-compile-1");
  CHECK(doc["ok"] == false);
  REQUIRE(doc["pieces"].size() == 1);
  CHECK(doc["pieces"][0]["piece"] == "dome");
  REQUIRE_FALSE(doc["diagnostics"].empty());
  CHECK(doc["diagnostics"].back()["severity"] == "internal error");
  CHECK_THAT(doc["diagnostics"].back()["message"].get<std::string>(), Catch::Contains(said));
  CHECK(each_warning_once(doc, j.err) >= 1);

  // The good compile's --json: the same warnings, each once.
  const ProcessResult good = run_weave(dir, {"compile", dir.file("dome.weave"), "-o", dir.file("good"), "--json"});
  INFO(good.out + good.err);
  CHECK(good.exit_code == 0);
  const auto good_doc = nlohmann::json::parse(good.out);
  CHECK(good_doc["ok"] == true);
  CHECK(each_warning_once(good_doc, good.err) >= 1);
}
