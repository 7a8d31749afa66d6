// `weave watch` end to end: saves in place and by rename, a failed edit, Ctrl-C, bad usage, and a served page in headless Chromium.
#include <catch2/catch.hpp>

#include <signal.h>

#include <filesystem>
#include <regex>
#include <string>

#include "../compiler/exports/live_chromium.hpp"
#include "../runtime/process.hpp"
#include "../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "watch_support.hpp"
#include "weave/diag/atomic_file.hpp"

using namespace weave;
using test::TempDir;

namespace {

// `weave watch` running in the background on `recipe` (two.weave), with `extra` arguments and `env`
// entries ("NAME=value"); killed when destroyed unless stopped.
struct Watching {
  const TempDir& dir;
  pid_t pid = -1;
  explicit Watching(const TempDir& d, std::vector<std::string> extra = {}, const std::string& recipe = "two.weave",
                    const std::vector<std::string>& env = {})
      : dir(d) {
    std::vector<std::string> args{test::weave_exe(), "watch", dir.file(recipe), "-o", dir.file("out"),
                                  "--stdlib", test::source_path("stdlib")};
    for (auto& e : extra) args.push_back(e);
    pid = test::spawn(args, dir.file("watch.out"), dir.file("watch.err"), "", env);
  }
  ~Watching() {
    if (pid > 0 && !test::has_exited(pid)) ::kill(pid, SIGKILL);
    if (pid > 0) test::wait_exit(pid);
  }
  // What it printed so far ("" before the child has opened its files).
  std::string out() const { return read(dir.file("watch.out")); }
  std::string err() const { return read(dir.file("watch.err")); }
  static std::string read(const std::string& path) {
    std::string text;
    diag::read_file_if_exists(path, text);
    return text;
  }
  bool says(const std::string& text) const {
    return test::eventually([&] { return out().find(text) != std::string::npos || test::has_exited(pid); }) &&
           out().find(text) != std::string::npos;
  }
  // Once it watches: the port of the URL it printed (0 when it printed none).
  int served_port() const {
    if (!says("weave watch: watching ")) return 0;
    std::smatch m;
    const std::string printed = out();
    return std::regex_search(printed, m, std::regex("weave watch: serving .* at http://127\\.0\\.0\\.1:([0-9]+)/\n"))
               ? std::stoi(m[1])
               : 0;
  }
  int stop() {
    ::kill(pid, SIGTERM);
    const int code = test::wait_exit(pid);
    pid = -1;
    return code;
  }
};

// Replaces `from` by `to` in `path` the way many editors save: a new file renamed over the old one.
void save_by_rename(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = test::slurp(path);
  text.replace(text.find(from), from.size(), to);
  diag::write_file_atomic(path + ".new~", text);
  std::filesystem::rename(path + ".new~", path);
}

// The same, written in place (truncate and write, as `echo >` or an editor without backups does).
void save_in_place(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = test::slurp(path);
  text.replace(text.find(from), from.size(), to);
  std::FILE* f = std::fopen(path.c_str(), "w");
  REQUIRE(f);
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

}  // namespace

TEST_CASE("watch cli: recompiles after a save in place and after a save by rename, and Ctrl-C ends it with 0", "[watch][cli]") {
  TempDir dir("watch-cli");
  test::write_two_pieces(dir.path().string());
  Watching w(dir);
  REQUIRE(w.says("weave watch: watching "));
  INFO(w.out() + w.err());
  CHECK_THAT(w.out(), Catch::Contains("weave watch: round 1: compiled chart, second -> " + dir.file("out")));

  save_in_place(dir.file("two.weave"), "  weft    = cotton\n", "  weft    = steel_wire\n");
  REQUIRE(w.says("weave watch: round 2: compiled second (kept chart: inputs unchanged)"));
  CHECK_THAT(test::slurp(dir.file("out/second.report.json")), Catch::Contains("steel_wire"));

  save_by_rename(dir.file("two.weave"), "  weft    = conductive_copper\n", "  weft    = steel_wire\n");
  REQUIRE(w.says("weave watch: round 3: compiled chart (kept second: inputs unchanged)"));
  CHECK_THAT(test::slurp(dir.file("out/chart.report.json")), Catch::Contains("steel_wire"));

  CHECK(w.stop() == 0);
  CHECK_THAT(w.out(), Catch::EndsWith("weave watch: stopped\n"));
}

TEST_CASE("watch cli: a failing edit keeps the last good outputs and says so", "[watch][cli]") {
  TempDir dir("watch-fail");
  test::write_two_pieces(dir.path().string());
  Watching w(dir);
  REQUIRE(w.says("weave watch: watching "));
  const std::string wcode = test::slurp(dir.file("out/second.wcode"));
  save_by_rename(dir.file("two.weave"), "  weft    = cotton\n", "  weft    = linen\n");
  REQUIRE(w.says("weave watch: the compile failed; " + dir.file("out") + " keeps the outputs of round 1"));
  CHECK_THAT(w.err(), Catch::Contains("two.weave:14:13: error: unknown material `linen`"));
  CHECK(test::slurp(dir.file("out/second.wcode")) == wcode);
  CHECK(w.stop() == 0);
}

TEST_CASE("watch cli: --predict goes on after a prediction's internal error and ends the session with exit 3 (tidy12)",
          "[watch][cli][predict]") {
  TempDir dir("watch-predict-bug");
  diag::write_file_atomic(dir.file("dome.weave"),
                          "import \"materials\"\npiece dome {\n  surface = hemisphere(radius = 16 mm)\n"
                          "  source  = plane(normal = [1, 0, 0], point = [0, 0, 0])\n"
                          "  stitch  = 2 mm by 1.04 mm\n  warp = cotton\n  weft = cotton\n}\n");
  // The test hook (docs/testing.md) makes dome's prediction break as a bug would.
  Watching w(dir, {"--predict"}, "dome.weave", {"WEAVE_TEST_PREDICTION_BUG=dome"});
  REQUIRE(w.says("weave watch: watching "));
  INFO(w.out() + w.err());
  CHECK_THAT(w.out(), Catch::Contains("weave watch: round 1: compiled dome -> " + dir.file("out")));
  CHECK_THAT(w.err(), Catch::Contains("weave watch: internal error: piece dome: the shape prediction failed: an internal "
                                      "error, a bug in weave (please report it with the recipe): WEAVE_TEST_PREDICTION_BUG"));
  CHECK_FALSE(test::slurp(dir.file("out/dome.wcode")).empty());  // the other outputs are written
  CHECK_THAT(test::slurp(dir.file("out/dome.report.json")), Catch::Contains("WEAVE_TEST_PREDICTION_BUG"));
  CHECK(w.stop() == 3);
  CHECK_THAT(w.out(), Catch::EndsWith("weave watch: stopped; the shape prediction met an internal error (above): exit 3\n"));
}

TEST_CASE("watch cli: bad usage exits 2, a missing recipe or a port in use 1", "[watch][cli]") {
  TempDir dir("watch-usage");
  const test::ProcessResult bad_port =
      test::run({test::weave_exe(), "watch", dir.file("two.weave"), "--serve", "localhost:99999"}, dir.path().string());
  CHECK(bad_port.exit_code == 2);
  CHECK_THAT(bad_port.err, Catch::Contains("--serve localhost:99999: expected [ADDR:]PORT with PORT 0..65535"));
  const int taken = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  REQUIRE(::bind(taken, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  REQUIRE(::listen(taken, 1) == 0);
  REQUIRE(::getsockname(taken, reinterpret_cast<sockaddr*>(&a), &len) == 0);
  test::write_two_pieces(dir.path().string());
  const std::string in_use = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
  const test::ProcessResult busy =
      test::run({test::weave_exe(), "watch", dir.file("two.weave"), "-o", dir.file("out"), "--serve", in_use},
                dir.path().string());
  ::close(taken);
  CHECK(busy.exit_code == 1);
  CHECK(busy.err == "weave: error: --serve: cannot listen on " + in_use +
                        ": Address already in use; choose another port, or 0 for a free one\n");
  CHECK(busy.out.empty());  // refused before the first compile
  const test::ProcessResult missing = test::run({test::weave_exe(), "watch", dir.file("none.weave")}, dir.path().string());
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.err, Catch::Contains(dir.file("none.weave") + ": error: cannot read recipe"));
}

TEST_CASE("watch cli: a served page reloads itself after an edit, and shows a failed one", "[watch][cli][serve][chromium]") {
  REQUIRE(std::system("command -v chromium >/dev/null 2>&1") == 0);
  TempDir dir("watch-live");
  test::write_two_pieces(dir.path().string());
  Watching w(dir, {"--serve", "0"});
  const int port = w.served_port();
  REQUIRE(port > 0);

  test::Scratch scratch;
  test::LiveChromium page("http://127.0.0.1:" + std::to_string(port) + "/chart.html", scratch.dir / "chromium");
  INFO(test::slurp(scratch.dir / "chromium" / "chromium.err"));
  REQUIRE(page.attached());
  const auto has = [&](const std::string& expression) {
    return test::eventually([&] { return page.evaluate(expression) == true; });
  };
  const std::string listening = "document.getElementById('weave-watch-reload') !== null && document.readyState === 'complete'";
  REQUIRE(has(listening));
  REQUIRE(has("document.getElementById('consumption-table').textContent.includes('conductive_copper')"));
  // A mark the page keeps until it is loaded again: only a reload the page does itself clears it.
  REQUIRE(page.evaluate("window.weaveTestMark = 1") == 1);

  save_by_rename(dir.file("two.weave"), "  weft    = conductive_copper\n", "  weft    = steel_wire\n");
  CHECK(has("window.weaveTestMark === undefined && document.readyState === 'complete' && "
            "document.getElementById('consumption-table').textContent.includes('steel_wire')"));
  CHECK(page.evaluate("performance.getEntriesByType('navigation')[0].type") == "reload");

  REQUIRE(page.evaluate("window.weaveTestMark = 2") == 2);
  save_by_rename(dir.file("two.weave"), "  weft    = steel_wire\n", "  weft    = linen\n");
  CHECK(has("(document.getElementById('weave-watch-status') || {}).textContent?.includes('unknown material `linen`') === true"));
  CHECK(page.evaluate("window.weaveTestMark") == 2);  // the last good page stays, with the failure above it
  CHECK(w.stop() == 0);
}

TEST_CASE("watch cli: the served folder refuses requests that leave it", "[watch][cli][serve]") {
  TempDir dir("watch-traversal");
  test::write_two_pieces(dir.path().string());
  Watching w(dir, {"--serve", "127.0.0.1:0"});
  const int p = w.served_port();
  REQUIRE(p > 0);
  CHECK(test::http_status(test::http_get(p, "/chart.wcode")) == 200);
  for (const char* target : {"/../two.weave", "/..%2ftwo.weave", "/..%2Ftwo.weave", "/..%5ctwo.weave", "//etc/passwd"}) {
    INFO(target);
    const std::string answer = test::http_get(p, target);
    CHECK(test::http_status(answer) == 403);
    CHECK_THAT(answer, !Catch::Contains("piece chart"));
  }
  CHECK(w.stop() == 0);
}
