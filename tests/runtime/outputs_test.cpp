// End-to-end tests of how weave writes its outputs and talks to the user (issue 15): devices and symlinks written through, all-or-nothing compile outputs, paths judged up front, plain messages, write errors, throttled progress, -q, debug options, SIGTERM, locks, colour.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "data_path.hpp"
#include "process.hpp"
#include "temp_dir.hpp"
#include "tmux.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"
#include "slurp.hpp"

using namespace weave;
using weave::test::TempDir;
using weave::test::run_weave;
namespace fs = std::filesystem;

namespace {

using weave::test::slurp;

/// The hemisphere example compiled into `dir`/ob: a 139-row job with two in-lay pauses.
std::string dome_job(const TempDir& dir) {
  const auto r = run_weave(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("ob"), "-q", "--no-predict"});
  REQUIRE(r.exit_code == 0);
  return dir.file("ob/dome.wcode");
}

/// Every file under `dir` whose name contains `part`.
std::vector<std::string> files_named(const fs::path& dir, const std::string& part) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(part) != std::string::npos) out.push_back(e.path().string());
  return out;
}

int count_lines_starting(const std::string& text, const std::string& prefix) {
  int n = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    if (line.rfind(prefix, 0) == 0) ++n;
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  return n;
}

}  // namespace

TEST_CASE("outputs: --report onto a device is written through, a write error there is exit 1", "[outputs][cli]") {
  TempDir dir("report-device");
  const std::string job = dome_job(dir);
  auto r = run_weave(dir, {"run", job, "-q", "-y", "--report", "/dev/full"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("/dev/full: error: cannot write file: No space left on device"));
  CHECK(fs::is_character_file("/dev/full"));  // not replaced by a regular file
  CHECK_FALSE(fs::exists("/dev/full.lock"));
  // /dev/stdout: the report lands on standard output.
  r = run_weave(dir, {"run", job, "-q", "-y", "--report", "/dev/stdout"});
  CHECK(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.out).at("format") == "weave-run-report-1");
  // The same writer serves compile: an output that is a device is written through.
  r = run_weave(dir, {"export", job, "--wif", "/dev/full"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("/dev/full: error: cannot write file: No space left on device"));
}

TEST_CASE("outputs: a symlinked output replaces its target and keeps the link, for run and compile",
          "[outputs][cli]") {
  TempDir dir("report-link");
  const std::string job = dome_job(dir);
  fs::create_directories(dir.path() / "real");
  // A dangling relative link: its target is created, in the target's folder.
  fs::create_symlink("real/r.json", dir.path() / "link.json");
  auto r = run_weave(dir, {"run", job, "-q", "-y", "--report", dir.file("link.json")});
  REQUIRE(r.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "link.json"));
  CHECK(nlohmann::json::parse(slurp(dir.file("real/r.json"))).at("completed") == true);
  CHECK(files_named(dir.path() / "real", ".tmp").empty());
  // An existing target, through the link again.
  r = run_weave(dir, {"run", job, "-q", "-y", "--report", dir.file("link.json")});
  REQUIRE(r.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "link.json"));
  // A journal through a link: the link is kept, the journal is its target.
  fs::create_symlink("real/j", dir.path() / "jlink");
  r = run_weave(dir, {"run", job, "-q", "-y", "--journal", dir.file("jlink")});
  REQUIRE(r.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "jlink"));
  CHECK(slurp(dir.file("real/j")).rfind("weave-journal 1", 0) == 0);
  // compile: ob/dome.wcode as a link to a file elsewhere is written through the link.
  fs::create_directories(dir.path() / "ob2");
  diag::write_file_atomic(dir.file("real/dome.wcode"), "OLD\n");
  fs::create_symlink(dir.file("real/dome.wcode"), dir.path() / "ob2/dome.wcode");
  r = run_weave(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("ob2"), "-q", "--no-predict"});
  REQUIRE(r.exit_code == 0);
  CHECK(fs::is_symlink(dir.path() / "ob2/dome.wcode"));
  CHECK(slurp(dir.file("real/dome.wcode")) == slurp(job));
}

TEST_CASE("outputs: compile is all or nothing when a folder is in the way", "[outputs][cli]") {
  TempDir dir("compile-in-the-way");
  fs::create_directories(dir.path() / "ob/dome.png");
  diag::write_file_atomic(dir.file("ob/dome.wcode"), "OLD\n");
  const auto r = run_weave(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("ob"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("ob/dome.png: error: cannot write file: it is a folder"));
  CHECK(r.err.find(".tmp") == std::string::npos);
  CHECK(slurp(dir.file("ob/dome.wcode")) == "OLD\n");
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.path() / "ob")) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  CHECK(left == std::vector<std::string>{"dome.png", "dome.wcode"});
}

TEST_CASE("outputs: compile is all or nothing on a full disk (a failing write of the last piece)", "[outputs]") {
  TempDir dir("compile-full-disk");
  const std::string ob = dir.file("ob");
  fs::create_directories(ob);
  diag::write_file_atomic(dir.file("ob/dome.wcode"), "OLD\n");
  const lang::Recipe recipe = lang::load_recipe(test::source_path("examples/hemisphere.weave"));
  pipeline::CompileOptions options;
  options.output_dir = ob;
  // The second piece's chart hits a full disk after every file of the first piece was staged.
  diag::testing::write_fault = [](const std::string& path) {
    return path.size() >= 10 && path.compare(path.size() - 10, 10, "chart.knit") == 0 ? ENOSPC : 0;
  };
  std::string message;
  try {
    pipeline::compile(recipe, options);
  } catch (const diag::UserError& e) {
    message = e.diagnostics().str();
  }
  diag::testing::write_fault = nullptr;
  CHECK_THAT(message, Catch::Contains("chart.knit: error: cannot write file: No space left on device"));
  CHECK(message.find(".tmp") == std::string::npos);
  CHECK(slurp(dir.file("ob/dome.wcode")) == "OLD\n");
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(ob)) left.push_back(e.path().filename().string());
  CHECK(left == std::vector<std::string>{"dome.wcode"});  // no temporaries, nothing new
  // Without the fault the same call writes every file.
  const pipeline::CompileResult ok = pipeline::compile(recipe, options);
  CHECK(ok.pieces.size() == 2);
  CHECK(slurp(dir.file("ob/dome.wcode")).rfind("OLD", 0) != 0);
}

TEST_CASE("outputs: the work beside the flush runs once for a compile that writes, never for one that does not",
          "[outputs]") {
  TempDir dir("compile-beside-flush");
  const lang::Recipe recipe = lang::load_recipe(test::source_path("examples/hemisphere.weave"));
  pipeline::CompileOptions options;
  options.output_dir = dir.file("ob");
  std::atomic<int> runs{0};
  options.while_flushing = [&runs] { ++runs; };
  // A staging failure: nothing is flushed, so nothing runs beside it.
  diag::testing::write_fault = [](const std::string& path) {
    return path.size() >= 10 && path.compare(path.size() - 10, 10, "chart.knit") == 0 ? ENOSPC : 0;
  };
  CHECK_THROWS_AS(pipeline::compile(recipe, options), diag::UserError);
  diag::testing::write_fault = nullptr;
  CHECK(runs == 0);
  // Not writing: nothing to flush.
  const pipeline::CompileResult dry = pipeline::compile(recipe, options, /*write=*/false);
  CHECK(dry.pieces.size() == 2);
  CHECK(runs == 0);
  CHECK(!fs::exists(dir.file("ob/dome.wcode")));
  // Writing two pieces: one flush, one run beside it, finished when compile returns.
  const pipeline::CompileResult ok = pipeline::compile(recipe, options);
  CHECK(runs == 1);
  CHECK(slurp(dir.file("ob/dome.wcode")) == ok.pieces.front().contents.front());
}

TEST_CASE("outputs: output paths are judged before the job runs, and no message names a .tmp file",
          "[outputs][cli]") {
  TempDir dir("up-front");
  const std::string job = dome_job(dir);
  for (const char* option : {"--report", "--journal", "--state", "--log"}) {
    INFO(option);
    std::vector<std::string> args{"run", job, "-y", option, dir.file("nodir/out")};
    if (option != std::string("--report")) args.insert(args.end(), {"--report", dir.file("r.json")});
    const auto r = run_weave(dir, args);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("nodir/out: error: cannot write file: the folder") &&
                          Catch::Contains("nodir does not exist; create it first"));
    CHECK(r.err.find(".tmp") == std::string::npos);
    CHECK(r.err.find("row ") == std::string::npos);  // no progress: nothing ran
    CHECK_FALSE(fs::exists(dir.file("r.json")));
    CHECK(files_named(dir.path(), ".lock").empty());
  }
  // The REPL's state file too.
  const auto repl = run_weave(dir, {"repl", job, "--state", dir.file("nodir/s.json")});
  CHECK(repl.exit_code == 1);
  CHECK_THAT(repl.err, Catch::Contains("nodir/s.json: error: cannot write file: the folder"));
  // A folder where a file is expected.
  fs::create_directories(dir.path() / "a-folder");
  auto r = run_weave(dir, {"run", job, "-q", "-y", "--report", dir.file("a-folder")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("a-folder: error: cannot write file: it is a folder, not a file"));
  // compile: a file where the output folder should be, refused before the geometry runs.
  diag::write_file_atomic(dir.file("afile"), "x");
  r = run_weave(dir, {"compile", test::source_path("examples/hemisphere.weave"), "-o", dir.file("afile/sub"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("a part of") && Catch::Contains("is a file, not a folder"));
}

TEST_CASE("outputs: bad state, profile and journal paths are told in plain words", "[outputs][cli]") {
  TempDir dir("plain-words");
  const std::string job = dome_job(dir);
  const auto no_internals = [](const std::string& err) {
    CHECK(err.find("json.exception") == std::string::npos);
    CHECK(err.find("parse error") == std::string::npos);
    CHECK(err.find("type_error") == std::string::npos);
  };
  diag::write_file_atomic(dir.file("s1.json"), "{}");
  auto r = run_weave(dir, {"run", job, "-q", "-y", "--state", dir.file("s1.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("not a valid machine state file: key `format` is missing"));
  no_internals(r.err);
  diag::write_file_atomic(dir.file("s2.json"), "{\"format\": 3}");
  r = run_weave(dir, {"run", job, "-q", "-y", "--state", dir.file("s2.json")});
  CHECK_THAT(r.err, Catch::Contains("key `format` must be a string"));
  no_internals(r.err);
  // A real state file with one value of the wrong type.
  REQUIRE(run_weave(dir, {"run", job, "-q", "-y", "--state", dir.file("s3.json")}).exit_code == 0);
  auto state = nlohmann::json::parse(slurp(dir.file("s3.json")));
  state["travels"] = "many";
  diag::write_file_atomic(dir.file("s3.json"), state.dump());
  r = run_weave(dir, {"run", job, "-q", "-y", "--state", dir.file("s3.json")});
  CHECK_THAT(r.err, Catch::Contains("key `travels` must be an integer"));
  no_internals(r.err);
  // Binary content: a short escaped excerpt, never the raw bytes.
  std::string binary = "\x7f" "ELF\x02\x01\x01";
  binary += std::string(200, '\0');
  diag::write_file_atomic(dir.file("s4.json"), binary);
  r = run_weave(dir, {"run", job, "-q", "-y", "--state", dir.file("s4.json")});
  CHECK_THAT(r.err, Catch::Contains("it holds binary data, not JSON text (it begins \"\\x7fELF\\x02"));
  CHECK(r.err.find('\0') == std::string::npos);
  CHECK(r.err.find('\x7f') == std::string::npos);
  CHECK(r.err.size() < 400);
  // --profile DIR, and a profile with a syntax error.
  r = run_weave(dir, {"run", job, "-q", "-y", "--profile", dir.path().string()});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot read machine profile") && Catch::Contains("it is a folder, not a file"));
  no_internals(r.err);
  diag::write_file_atomic(dir.file("p.json"), "{\"name\": tru}");
  r = run_weave(dir, {"run", job, "-q", "-y", "--profile", dir.file("p.json")});
  CHECK_THAT(r.err, Catch::Contains("p.json: machine profile: not valid JSON at line 1, column 13, near \"}\""));
  no_internals(r.err);
  // A journal path that is a folder: "a folder", not "already exists: pass --resume".
  fs::create_directories(dir.path() / "JD");
  r = run_weave(dir, {"run", job, "-q", "-y", "--journal", dir.file("JD")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("it is a folder, not a file"));
  CHECK(r.err.find("already exists") == std::string::npos);
  r = run_weave(dir, {"run", job, "-q", "-y", "--journal", dir.file("JD"), "--resume", "--state", dir.file("s9.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("is a folder, not a"));
  CHECK(files_named(dir.path(), ".lock").empty());
}

TEST_CASE("outputs: write errors on stdout and on --log are exit 1 with a message", "[outputs][cli]") {
  TempDir dir("write-errors");
  const std::string job = dome_job(dir);
  const auto to_full = [&](std::vector<std::string> args) {
    args.insert(args.begin(), test::weave_exe());
    const pid_t pid = test::spawn(args, "/dev/full", dir.file("err.txt"));
    test::ProcessResult r;
    r.exit_code = test::wait_exit(pid);
    r.err = slurp(dir.file("err.txt"));
    return r;
  };
  auto r = to_full({"check", job});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("weave: cannot write to standard output: No space left on device"));
  r = to_full({"--help"});
  CHECK(r.exit_code == 1);
  r = to_full({"check", job, "-q"});  // nothing written: nothing failed
  CHECK(r.exit_code == 0);
  const auto log = run_weave(dir, {"run", job, "-q", "-y", "--log", "/dev/full"});
  CHECK(log.exit_code == 1);
  CHECK_THAT(log.err, Catch::Contains("the job finished, but cannot write the log /dev/full: No space left on device"));
}

TEST_CASE("outputs: off a terminal progress is throttled to a few lines, -v gives every row", "[outputs][cli]") {
  TempDir dir("progress");
  const std::string job = dome_job(dir);
  auto r = run_weave(dir, {"run", job, "-y"});
  REQUIRE(r.exit_code == 0);
  const int lines = count_lines_starting(r.err, "row ");
  CHECK(lines >= 2);  // the first row and the last
  CHECK(lines <= 4);  // not one per row (139)
  CHECK_THAT(r.err, Catch::Contains("row 139/139 100.0%"));
  CHECK(r.err.find('\033') == std::string::npos);
  r = run_weave(dir, {"run", job, "-y", "-v"});
  REQUIRE(r.exit_code == 0);
  CHECK(count_lines_starting(r.err, "row ") == 139);
  // Stopped early (a pause without --yes): the last row woven is the last line.
  r = run_weave(dir, {"run", job});
  CHECK(r.exit_code == 1);
  CHECK(count_lines_starting(r.err, "row ") <= 3);
  CHECK_THAT(r.err, Catch::Contains("row 40/139"));
}

TEST_CASE("outputs: -q prints errors only, the default adds notes and progress", "[outputs][cli]") {
  TempDir dir("quiet");
  const std::string job = dome_job(dir);
  auto r = run_weave(dir, {"run", job, "-y", "-q"});
  CHECK(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out.empty());
  r = run_weave(dir, {"run", job, "-y"});
  CHECK_THAT(r.err, Catch::Contains("auto-continued (--yes)"));
  CHECK_THAT(r.out, Catch::Contains("139 of 139 rows woven"));
  // A stop is an error: -q still says why.
  r = run_weave(dir, {"run", job, "-q"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("needs the operator"));
  CHECK(r.err.find("row ") != 0);
  // -q and -v together are a usage error.
  CHECK(run_weave(dir, {"run", job, "-q", "-v"}).exit_code == 2);
  // compile -q: no "kept an open ... piece" notes (the vest front's corners), no summary.
  const std::string sensor = test::source_path("examples/touch_sensor.weave");
  r = run_weave(dir, {"compile", sensor, "-o", dir.file("ts"), "--no-predict"});
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("note: warp isocurve") && Catch::Contains("kept an open"));
  r = run_weave(dir, {"compile", sensor, "-o", dir.file("ts"), "-q", "--no-predict"});
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("note:") == std::string::npos);
  CHECK(r.out.empty());
}

TEST_CASE("outputs: --debug-dir is created, --dump-after bogus is refused up front, --piece compiles one piece",
          "[outputs][cli]") {
  TempDir dir("debug");
  const std::string dome = test::source_path("examples/hemisphere.weave");
  auto r = run_weave(dir, {"compile", dome, "-o", dir.file("ob"), "-q", "--piece", "dome", "--debug-dir",
                           dir.file("dbg/deeper"), "--no-predict"});
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(dir.file("dbg/deeper/dome.field.ply")));
  diag::write_file_atomic(dir.file("afile"), "x");
  r = run_weave(dir, {"compile", dome, "-o", dir.file("ob2"), "--debug-dir", dir.file("afile"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("--debug-dir") && Catch::Contains("a file is in the way"));
  CHECK_FALSE(fs::exists(dir.file("ob2")));
  r = run_weave(dir, {"compile", dome, "-o", dir.file("ob3"), "--debug-dir", dir.file("dbg3"), "--dump-after", "bogus", "--no-predict"});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("there is no pass `bogus`"));
  CHECK_FALSE(fs::exists(dir.file("ob3")));
  CHECK_FALSE(fs::exists(dir.file("dbg3")));
  // Another piece's missing chart does not stop --piece; without --piece it is an error.
  diag::write_file_atomic(dir.file("two.weave"), "import \"materials\"\n"
                                                 "piece good {\n  knitmap = \"" + test::source_path("examples/chart.knit") +
                                                     "\"\n  stitch = 2 mm by 1 mm\n  warp = cotton\n  weft = cotton\n}\n"
                                                     "piece bad {\n  knitmap = \"missing.knit\"\n  stitch = 2 mm by 1 mm\n"
                                                     "  warp = cotton\n  weft = cotton\n}\n");
  r = run_weave(dir, {"compile", dir.file("two.weave"), "-o", dir.file("ob4"), "--piece", "good", "-q", "--no-predict"});
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(dir.file("ob4/good.wcode")));
  CHECK_FALSE(fs::exists(dir.file("ob4/bad.wcode")));
  r = run_weave(dir, {"compile", dir.file("two.weave"), "-o", dir.file("ob5"), "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("two.weave:9:") && Catch::Contains("cannot find chart `missing.knit`"));
  r = run_weave(dir, {"compile", dir.file("two.weave"), "-o", dir.file("ob5"), "--piece", "bad", "--no-predict"});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot find chart `missing.knit`"));
}

TEST_CASE("outputs: SIGTERM and SIGHUP stop a run like Ctrl-C (parked, journaled, reported, resumable)",
          "[outputs][cli][signals]") {
  TempDir dir("sigterm");
  const std::string job = dome_job(dir);
  std::string ctrl_c_message;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    INFO("signal " << sig);
    const std::string tag = std::to_string(sig);
    const std::string state = dir.file("s" + tag), journal = dir.file("j" + tag), report = dir.file("r" + tag + ".json");
    const pid_t pid = test::spawn({test::weave_exe(), "run", job, "-y", "--speed", "3000", "--state", state, "--journal",
                                   journal, "--report", report},
                                  dir.file("out" + tag), dir.file("err" + tag));
    // Wait until it is weaving (the journal holds a done record), then signal it.
    for (int i = 0; i < 200 && slurp(journal).find("done") == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::kill(pid, sig);
    CHECK(test::wait_exit(pid) == 1);
    const std::string err = slurp(dir.file("err" + tag));
    CHECK_THAT(err, Catch::Contains("weave run: stopped by the operator before row") &&
                        Catch::Contains("continue with:\n  ") && Catch::Contains(" --resume"));
    const std::string message = err.substr(err.find("weave run: stopped"));
    const std::string words = message.substr(0, message.find(" before"));
    if (sig == SIGINT) ctrl_c_message = words;
    CHECK(words == ctrl_c_message);
    const auto rep = nlohmann::json::parse(slurp(report));
    CHECK(rep.at("completed") == false);
    CHECK_THAT(rep.at("stopped").get<std::string>(), Catch::Contains("stopped by the operator"));
    CHECK(rep.at("interruption_seconds").get<double>() > 0);  // parked: the park is interruption time
    CHECK_THAT(slurp(journal), Catch::Contains("\ninterruption "));  // and journaled
    CHECK(files_named(dir.path(), ".lock").empty());
    const auto resumed = run_weave(dir, {"run", job, "-q", "-y", "--state", state, "--journal", journal, "--resume"});
    CHECK(resumed.exit_code == 0);
  }
}

TEST_CASE("outputs: lock files are removed after refused and finished runs, and still protect", "[outputs][cli]") {
  TempDir dir("locks");
  const std::string job = dome_job(dir);
  const std::string journal = dir.file("j"), state = dir.file("s.json");
  REQUIRE(run_weave(dir, {"run", job, "-q", "-y", "--journal", journal, "--state", state}).exit_code == 0);
  CHECK(files_named(dir.path(), ".lock").empty());
  // Refused: the journal exists.
  auto r = run_weave(dir, {"run", job, "-q", "-y", "--journal", journal, "--state", state});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("already exists"));
  CHECK(files_named(dir.path(), ".lock").empty());
  // Refused after both locks were taken: the simulator cannot read its state file.
  diag::write_file_atomic(dir.file("bad-state.json"), "{}");
  r = run_weave(dir, {"run", job, "-q", "-y", "--journal", dir.file("j2"), "--state", dir.file("bad-state.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("not a valid machine state file"));
  CHECK(files_named(dir.path(), ".lock").empty());
  // Refused by a usage error in the middle of the checks.
  r = run_weave(dir, {"run", job, "-q", "--resume", "--journal", dir.file("j3")});
  CHECK(r.exit_code == 2);
  CHECK(files_named(dir.path(), ".lock").empty());
  // Held by another process: refused, and the holder's lock stays.
  {
    diag::FileLock held(state, "machine state file");
    r = run_weave(dir, {"run", job, "-q", "-y", "--state", state});
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("is in use by another weave process (pid " + std::to_string(::getpid()) + ")"));
    CHECK(fs::exists(state + ".lock"));
  }
  CHECK_FALSE(fs::exists(state + ".lock"));
}

TEST_CASE("outputs: TERM=dumb and NO_COLOR give the REPL no colour codes on a terminal", "[outputs][repl][tmux]") {
  REQUIRE(test::Tmux::available());
  for (const std::string env : {"TERM=dumb", "TERM=xterm-256color NO_COLOR=1", "TERM=xterm-256color"}) {
    INFO(env);
    TempDir dir("repl-colour");
    test::Tmux t(dir.path().string(), "env HOME=" + dir.path().string() + " " + env + " " + test::weave_exe() + " repl " +
                                          test::data_path("acceptance/knit/sample1.wcode") + " --backend sim");
    REQUIRE(t.started());
    CHECK(t.wait_for("weave>"));
    t.keys("'step 3' Enter");
    CHECK(t.wait_for("row 3/18"));
    t.keys("'show' Enter");
    CHECK(t.wait_for("legend"));
    const bool coloured = t.capture().find("\033[") != std::string::npos;
    CHECK(coloured == (env == "TERM=xterm-256color"));
    t.keys("'quit' Enter");
    CHECK(t.wait_exit());
  }
}

TEST_CASE("outputs: SIGTERM while a pause waits for the operator on a terminal stops and parks", "[outputs][tmux][signals]") {
  REQUIRE(test::Tmux::available());
  TempDir dir("sigterm-prompt");
  const std::string job = dome_job(dir);
  const std::string state = dir.file("s.json"), report = dir.file("r.json");
  // The exit status lands in a file: the session ends with the program.
  test::Tmux t(dir.path().string(), "env TERM=xterm-256color " + test::weave_exe() + " run " + job + " --state " + state +
                                        " --report " + report + " -q; echo $? > " + dir.file("rc"));
  REQUIRE(t.started());
  REQUIRE(t.wait_for("Press Enter when done"));
  const std::string holder = slurp(state + ".lock");  // the lock file holds the run's pid
  REQUIRE_FALSE(holder.empty());
  ::kill(static_cast<pid_t>(std::stol(holder)), SIGTERM);
  CHECK(t.wait_exit());
  CHECK(slurp(dir.file("rc")) == "1\n");
  const auto rep = nlohmann::json::parse(slurp(report));
  CHECK(rep.at("completed") == false);
  CHECK(rep.at("interruption_seconds").get<double>() > 0);  // parked
  CHECK_FALSE(fs::exists(state + ".lock"));
}
