// `weave` end to end on values (issue 15 items 3-7, 12, 19): profile ranges, --speed, one time estimate, check's verdict, --json, numbers in messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "../runtime/process.hpp"
#include "../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/hal/backends.hpp"
#include "weave/runtime/console.hpp"
#include "weave/runtime/report.hpp"
#include "weave/runtime/load.hpp"
#include "slurp.hpp"

using namespace weave;
using test::ProcessResult;
using test::TempDir;
using test::run_weave;

namespace {

using weave::test::slurp;

// Compiles examples/<name>.weave into dir/out; returns the first piece's W-code path.
std::string compiled(const TempDir& dir, const std::string& name, const std::string& piece) {
  const ProcessResult c = run_weave(dir, {"compile", "-q", test::source_path("examples/" + name + ".weave"), "-o", dir.file("out"), "--no-predict"});
  REQUIRE(c.exit_code == 0);
  return dir.file("out/" + piece + ".wcode");
}

// The W-code with `from` replaced by `to` once, written next to it.
std::string edited(const TempDir& dir, const std::string& wcode, const std::string& from, const std::string& to) {
  std::string text = slurp(wcode);
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  const std::string path = dir.file("edited.wcode");
  diag::write_file_atomic(path, text);
  return path;
}

}  // namespace

TEST_CASE("values cli: a profile value out of range is exit 1 naming the key and the range, never exit 3", "[cli][values]") {
  TempDir dir("profile");
  const std::string job = compiled(dir, "chart", "chart");
  diag::write_file_atomic(dir.file("big.json"), R"({"timings_s": {"shuttle_travel": 1e308}})");
  const ProcessResult r = run_weave(dir, {"run", job, "--profile", dir.file("big.json"), "--report", dir.file("r.json"), "-q", "-y"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("profile key `timings_s.shuttle_travel` must be a number in 0.001..3600 s, not 1e+308"));
  // A W-code whose file name is not UTF-8 still gets its report (no serialisation error, exit 0).
  const std::string odd = dir.file("job\xff.wcode");
  diag::write_file_atomic(odd, slurp(job));
  const ProcessResult ok = run_weave(dir, {"run", odd, "--report", dir.file("r.json"), "-q", "-y"});
  CHECK(ok.exit_code == 0);
  const auto rep = nlohmann::json::parse(slurp(dir.file("r.json")));
  CHECK(rep["estimated_minutes"].is_number());
  CHECK(std::isfinite(rep["estimated_minutes"].get<double>()));
}

TEST_CASE("values cli: --speed is 0 or within 0.001..1000000, and numeric options print readable ranges", "[cli][values]") {
  TempDir dir("speed");
  const std::string job = compiled(dir, "chart", "chart");
  for (const char* bad : {"1e-300", "1e-12", "-1", "1e7", "nan", "fast"}) {
    INFO(bad);
    const ProcessResult r = run_weave(dir, {"run", job, "--speed", bad, "-q"});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("must be 0 (as fast as possible) or from 0.001 to 1000000"));
  }
  CHECK(run_weave(dir, {"run", job, "--speed", "0", "-q", "-y"}).exit_code == 0);
  CHECK(run_weave(dir, {"run", job, "--speed", "1000000", "-q", "-y"}).exit_code == 0);
  for (const char* cmd : {"run", "check"}) {
    const ProcessResult w = run_weave(dir, {cmd, job, "--machine-warps", "0"});
    CHECK(w.exit_code == 2);
    CHECK_THAT(w.err, Catch::Contains("not in range 1 to 1000000"));
    CHECK(w.err.size() < 200);
  }
  const ProcessResult help = run_weave(dir, {"run", "--help"});
  CHECK_THAT(help.out, Catch::Contains("wins over everything; default: --profile's `warps`"));
}

TEST_CASE("values cli: the progress ETA never goes negative or overflows", "[cli][values][progress]") {
  TempDir dir("eta");
  const std::string job_path = compiled(dir, "chart", "chart");
  hal::Profile profile = hal::Profile::prototype();
  const runtime::Job job = runtime::load_job_for_machine(job_path, profile, {});
  for (double speed : {1e-300, 1e-3, 1.0}) {
    INFO(speed);
    std::FILE* out = std::tmpfile();
    runtime::Progress progress(job, out, false, speed);
    progress.set_estimate(runtime::dry_run(job, profile).estimated_minutes * 60, profile.timings.inlay_s);
    const auto sim = hal::open_backend("replay", profile, {});
    runtime::AlwaysResume op;
    runtime::Executor* exp = nullptr;
    runtime::Executor ex(job, *sim, nullptr, &op, [&](const runtime::Event& e) { progress.event(e, *exp, sim->state()); });
    exp = &ex;
    ex.run();
    std::rewind(out);
    std::string text;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, out)) > 0;) text.append(buf, n);
    std::fclose(out);
    CHECK(text.find("ETA -") == std::string::npos);
    CHECK(std::regex_search(text, std::regex(R"(ETA (\d+:\d\d:\d\d|\d+d \d\d:\d\d:\d\d|>9999d) )")));
    if (speed < 1e-100) CHECK_THAT(text, Catch::Contains("ETA >9999d"));
    if (speed == 1e-3) CHECK(std::regex_search(text, std::regex(R"(ETA \d+d \d\d:\d\d:\d\d)")));
  }
}

TEST_CASE("values cli: compile, check, run and the progress agree on one estimate for examples/inlay.weave", "[cli][values][estimate]") {
  TempDir dir("estimate");
  const ProcessResult c = run_weave(dir, {"compile", "--json", test::source_path("examples/inlay.weave"), "-o", dir.file("out"), "--no-predict"});
  REQUIRE(c.exit_code == 0);
  const auto cj = nlohmann::json::parse(c.out);
  const double compiled_min = cj["pieces"][0]["estimated_minutes"].get<double>();
  const std::string job = dir.file("out/dome_inlay.wcode");
  const auto report = nlohmann::json::parse(slurp(dir.file("out/dome_inlay.report.json")));
  CHECK(report["estimated_weaving_min"].get<double>() == Approx(compiled_min).epsilon(1e-9));
  const ProcessResult k = run_weave(dir, {"check", "--json", job});
  REQUIRE(k.exit_code == 0);
  const double checked_min = nlohmann::json::parse(k.out)["dry_run"]["estimated_minutes"].get<double>();
  const ProcessResult r = run_weave(dir, {"run", job, "-y", "--report", dir.file("run.json")});
  REQUIRE(r.exit_code == 0);
  const double run_min = nlohmann::json::parse(slurp(dir.file("run.json")))["estimated_minutes"].get<double>();
  CHECK(checked_min == Approx(compiled_min).margin(0.01));
  CHECK(run_min == Approx(compiled_min).margin(0.01));
  CHECK(compiled_min > 145);  // 139 rows + 4 in-lays of 90 s: the in-lays are in every one of them
  // The progress line counts the same job time: its last row is at most the total (the park
  // of E follows it), never beyond it.
  std::smatch m;
  std::string last = r.err.substr(r.err.rfind("row 139/139"));
  REQUIRE(std::regex_search(last, m, std::regex(R"(machine time ([0-9.]+) of ([0-9.]+) min)")));
  CHECK(std::stod(m[1].str()) <= std::stod(m[2].str()));
  CHECK(std::stod(m[1].str()) >= std::stod(m[2].str()) - 0.2);
  CHECK(std::stod(m[2].str()) == Approx(compiled_min).margin(0.06));
}

TEST_CASE("values cli: check prints its verdict only after every check", "[cli][values][check]") {
  TempDir dir("verdict");
  const std::string job = compiled(dir, "hemisphere", "dome");
  // A stitch width the reed cannot weave: exit 1 and no "ok" line.
  const ProcessResult w = run_weave(dir, {"check", edited(dir, job, "@stitch width_mm=2", "@stitch width_mm=3")});
  CHECK(w.exit_code == 1);
  CHECK(w.out.find("ok") == std::string::npos);
  CHECK_THAT(w.err, Catch::Contains("@stitch width_mm=3 but machine `prototype` has a fixed reed pitch of 2 mm"));
  // A stitch height outside the machine's range: refused by check and run as compile would.
  const std::string tall = edited(dir, job, "height_mm=1.04", "height_mm=100");
  for (const char* cmd : {"check", "run"}) {
    std::vector<std::string> args{cmd, tall, "-q"};
    if (std::string(cmd) == "run") args.push_back("-y");
    const ProcessResult h = run_weave(dir, args);
    INFO(cmd);
    CHECK(h.exit_code == 1);
    CHECK_THAT(h.err, Catch::Contains("@stitch height_mm=100 is outside machine `prototype`'s stitch height range 0.5..4 mm"));
  }
}

TEST_CASE("values cli: a job narrower than the machine runs, a wider one is refused", "[cli][values][check]") {
  TempDir dir("narrow");
  const std::string job = compiled(dir, "hemisphere", "dome");  // 71 warps, compiled for 100
  const ProcessResult c = run_weave(dir, {"check", job, "--machine-warps", "80"});
  CHECK(c.exit_code == 0);
  CHECK_THAT(c.out, Catch::Contains("ok: 139 rows x 71 warps (machine limit 80 warps, from --machine-warps)"));
  CHECK(run_weave(dir, {"run", job, "--machine-warps", "80", "-y", "-q"}).exit_code == 0);
  for (const char* cmd : {"check", "run"}) {
    std::vector<std::string> args{cmd, job, "--machine-warps", "60", "-q"};
    if (std::string(cmd) == "run") args.push_back("-y");
    const ProcessResult r = run_weave(dir, args);
    INFO(cmd);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("71 warps") && Catch::Contains("60"));
  }
}

TEST_CASE("values cli: check --json and compile --json print one documented document on stdout", "[cli][values][json]") {
  TempDir dir("json");
  const ProcessResult c = run_weave(dir, {"compile", "--json", test::source_path("examples/hemisphere.weave"), "-o", dir.file("out"), "--no-predict"});
  REQUIRE(c.exit_code == 0);
  const auto cj = nlohmann::json::parse(c.out);  // stdout is only the JSON
  CHECK(cj["format"] == "weave-compile-1");
  CHECK(cj["ok"] == true);
  REQUIRE(cj["pieces"].size() == 2);
  CHECK(cj["pieces"][0]["piece"] == "dome");
  CHECK(cj["pieces"][0]["warps"].is_number_integer());
  CHECK(cj["pieces"][0]["rows"] == 139);
  CHECK(cj["pieces"][0]["files"][0] == dir.file("out/dome.wcode"));
  CHECK(cj["diagnostics"].is_array());

  const ProcessResult k = run_weave(dir, {"check", "--json", dir.file("out/dome.wcode")});
  REQUIRE(k.exit_code == 0);
  const auto kj = nlohmann::json::parse(k.out);
  CHECK(kj["format"] == "weave-check-1");
  CHECK(kj["ok"] == true);
  CHECK(kj["rows"] == 139);
  CHECK(kj["warps"] == 71);
  CHECK(kj["machine_warps"] == 100);
  // The weft per row is each row's length on the surface (to 0.01 mm), no longer whole s_w steps.
  CHECK(kj["dry_run"]["weft_mm"].is_number());
  CHECK(kj["dry_run"]["weft_mm"].get<double>() > 0);
  CHECK(kj["dry_run"]["warp_max_mm"] == 144.56);

  // A refused file: exit 1, ok false, the located errors in the document and on stderr.
  const ProcessResult bad = run_weave(dir, {"check", "--json", edited(dir, dir.file("out/dome.wcode"), "@stitch width_mm=2", "@stitch width_mm=3")});
  CHECK(bad.exit_code == 1);
  const auto bj = nlohmann::json::parse(bad.out);
  CHECK(bj["ok"] == false);
  REQUIRE(bj["diagnostics"].size() >= 1);
  CHECK(bj["diagnostics"][0]["line"] == 6);
  CHECK_THAT(bj["diagnostics"][0]["message"].get<std::string>(), Catch::Contains("reed pitch"));
  CHECK_THAT(bad.err, Catch::Contains("reed pitch"));
  diag::write_file_atomic(dir.file("bad.weave"), "piece p {\n");
  const ProcessResult cb = run_weave(dir, {"compile", "--json", dir.file("bad.weave"), "-o", dir.file("o2"), "--no-predict"});
  CHECK(cb.exit_code == 1);
  const auto cbj = nlohmann::json::parse(cb.out);
  CHECK(cbj["ok"] == false);
  CHECK(cbj["diagnostics"][0]["severity"] == "error");
}

// Every float of a JSON document is the shortest text of at most 12 significant digits, and no
// float is integral (those are written as integers).
static void check_tidy(const nlohmann::json& j, const std::string& where) {
  if (j.is_object() || j.is_array()) {
    for (const auto& v : j) check_tidy(v, where);
  } else if (j.is_number_float()) {
    const double x = j.get<double>();
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    INFO(where << ": " << j.dump());
    CHECK(std::strtod(buf, nullptr) == x);
    CHECK(x != std::floor(x));
  }
}

TEST_CASE("values cli: reports carry integers as integers and no float noise", "[cli][values][json]") {
  TempDir dir("noise");
  const std::string job = compiled(dir, "hemisphere", "dome");
  const std::string report = slurp(dir.file("out/dome.report.json"));
  CHECK_FALSE(std::regex_search(report, std::regex(R"(: -?\d+\.0[,\n])")));
  check_tidy(nlohmann::json::parse(report), "report.json");
  REQUIRE(run_weave(dir, {"run", job, "-y", "-q", "--report", dir.file("run.json")}).exit_code == 0);
  const std::string run = slurp(dir.file("run.json"));
  CHECK_FALSE(std::regex_search(run, std::regex(R"(: -?\d+\.0[,\n])")));
  check_tidy(nlohmann::json::parse(run), "run.json");
  // The dry-run line: a range only when the ends differ, lengths fixed-point.
  const ProcessResult k = run_weave(dir, {"check", job});
  CHECK_THAT(k.out, Catch::Contains("warp 7.28..144.56 mm per thread, weft 13166.47 mm"));
  CHECK_FALSE(std::regex_search(k.out, std::regex(R"(\de\+\d)")));
}

TEST_CASE("values cli: knit2wcode --png of a 500000-column chart writes a downscaled picture, nothing from libpng", "[cli][values][png]") {
  TempDir dir("png");
  std::string knit;
  for (char c : {'>', '<', '>'}) knit += std::string(500000, c) + "\n";
  diag::write_file_atomic(dir.file("wide.knit"), knit);
  const ProcessResult r = run_weave(dir, {"knit2wcode", dir.file("wide.knit"), "--png", dir.file("wide.png"), "-o", dir.file("wide.wcode")});
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("libpng") == std::string::npos);
  const std::string png = slurp(dir.file("wide.png"));
  REQUIRE(png.size() > 24);
  CHECK(png.substr(1, 3) == "PNG");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  CHECK(be32(16) <= 8192 + 64);  // IHDR width: within the picture limit
  CHECK(be32(20) >= 1);
}

TEST_CASE("values cli: the REPL's status shows the same job estimate as check", "[cli][values][estimate]") {
  TempDir dir("repl");
  const std::string job = compiled(dir, "inlay", "dome_inlay");
  const ProcessResult k = run_weave(dir, {"check", "--json", job});
  REQUIRE(k.exit_code == 0);
  const double checked = nlohmann::json::parse(k.out)["dry_run"]["estimated_minutes"].get<double>();
  const ProcessResult r = test::run({test::weave_exe(), "repl", job}, dir.path().string(), "status\nquit\n");
  CHECK(r.exit_code == 0);
  char expect[64];
  std::snprintf(expect, sizeof expect, "job time 0 of %.1f min (in-lays included)", checked);
  CHECK_THAT(r.out, Catch::Contains(expect));
}

TEST_CASE("values cli: after a stop and --resume the progress never passes its total", "[cli][values][estimate]") {
  TempDir dir("resume");
  const std::string job = compiled(dir, "inlay", "dome_inlay");
  const std::vector<std::string> common{"run", job, "--journal", dir.file("j"), "--state", dir.file("s.json")};
  // Without --yes and without a terminal the run stops (and parks) at the first in-lay pause.
  const ProcessResult first = run_weave(dir, common);
  CHECK(first.exit_code == 1);
  CHECK_THAT(first.err, Catch::Contains("continue with:\n  ") && Catch::Contains(" --resume"));
  std::vector<std::string> resume = common;
  resume.insert(resume.end(), {"--resume", "-y", "--report", dir.file("r.json")});
  const ProcessResult second = run_weave(dir, resume);
  REQUIRE(second.exit_code == 0);
  const double estimate = nlohmann::json::parse(slurp(dir.file("r.json")))["estimated_minutes"].get<double>();
  const std::regex line(R"(machine time ([0-9.]+) of ([0-9.]+) min)");
  int lines = 0;
  for (auto it = std::sregex_iterator(second.err.begin(), second.err.end(), line); it != std::sregex_iterator(); ++it) {
    CHECK(std::stod((*it)[1].str()) <= std::stod((*it)[2].str()));
    CHECK(std::stod((*it)[2].str()) == Approx(estimate).margin(0.06));
    ++lines;
  }
  CHECK(lines >= 1);
}

TEST_CASE("values cli: export's located errors carry one prefix, not two", "[cli][values]") {
  TempDir dir("export-prefix");
  const auto r = test::run({test::weave_exe(), "export", "-"}, dir.path().string(), "A\nB01\nC11\nD0\nE\n");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("<stdin>: error: name the outputs (--wif, --jacquard, --html) when reading stdin"));
  CHECK_THAT(r.err, !Catch::Contains("weave: error: <stdin>: error:"));
  diag::write_file_atomic(dir.file("r.json"), "not json");
  diag::write_file_atomic(dir.file("j.wcode"), "A\nB01\nC11\nD0\nE\n");
  const auto j = run_weave(dir, {"export", dir.file("j.wcode"), "--report", dir.file("r.json"), "--wif", dir.file("j.wif")});
  CHECK(j.exit_code == 1);
  CHECK_THAT(j.err, Catch::Contains(dir.file("r.json") + ": error: not a compile report"));
  CHECK_THAT(j.err, !Catch::Contains(": error: " + dir.file("r.json") + ": error:"));
}
