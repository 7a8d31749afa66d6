// End to end: every example compiled by `weave compile`, its WIF and jacquard image checked against its W-code,
// its page opened in headless Chromium; and `weave export` on W-code from elsewhere.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <thread>

#include "chromium.hpp"
#include "data_path.hpp"
#include "expect.hpp"
#include "run_weave.hpp"
#include "test_files.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace fs = std::filesystem;
using weave::test::Scratch;
using weave::test::shell_quote;
using weave::test::slurp;
using weave::test::run_weave;
using weave::test::Run;

namespace {

// The page rendered its 3D view: the script said so, the console is silent, and the canvas is not blank.
void check_renders(const weave::test::PageRun& r, const std::string& what) {
  INFO(what << ": status " << r.status << ": " << r.status_text);
  CHECK(r.status == "ok");
  for (const auto& line : r.console) FAIL_CHECK("console: " << line);
  REQUIRE(r.vw > 0);
  REQUIRE(r.vh > 0);
  const auto st = weave::test::viewport_stats(r);
  INFO("viewport luminance stddev " << st.stddev << ", drawn share " << st.drawn);
  CHECK(st.stddev > 8.0);
  CHECK(st.drawn > 0.03);
}

void check_page_renders(const fs::path& html, const Scratch& s) {
  check_renders(weave::test::open_in_chromium(html, s), html.string());
}

}  // namespace

TEST_CASE("examples: the WIF liftplan and the jacquard image equal the B rows, and the page renders in Chromium",
          "[exports][examples][chromium]") {
  REQUIRE(std::system("command -v chromium >/dev/null 2>&1") == 0);  // bootstrap installs it
  std::vector<fs::path> recipes;
  for (const auto& e : fs::directory_iterator(weave::test::source_path("examples")))
    if (e.path().extension() == ".weave") recipes.push_back(e.path());
  std::sort(recipes.begin(), recipes.end());
  REQUIRE(recipes.size() >= 9);
  Scratch s;
  std::map<std::string, fs::path> pages;  // piece -> its page (a piece two recipes share is opened once)
  for (const fs::path& recipe : recipes) {
    INFO(recipe.string());
    const std::string out = "out-" + recipe.stem().string();
    const Run c = run_weave(s, "compile -q --no-predict " + shell_quote(recipe.string()) + " -o " + out);
    REQUIRE(c.code == 0);
    for (const auto& e : fs::directory_iterator(s / out)) {
      if (e.path().extension() != ".wcode") continue;
      const std::string piece = e.path().stem().string();
      INFO("piece " << piece);
      const fs::path base = s / out / piece;
      const auto rows = weave::test::rows_from(weave::wcode::load_wcode(e.path().string()));
      const auto ini = weave::test::check_wif(slurp(base.string() + ".wif"), rows);
      CHECK(ini.at("TEXT", "Title") == piece);
      weave::test::check_jacquard(slurp(base.string() + ".jacquard.png"), rows);
      pages.emplace(piece, base.string() + ".html");
    }
  }
  REQUIRE(pages.count("dome") == 1);
  REQUIRE(pages.count("chart") == 1);

  // Chromium is mostly waiting: two at a time. The worker threads only run it; the checks follow here.
  std::vector<std::pair<std::string, fs::path>> todo(pages.begin(), pages.end());
  std::vector<weave::test::RawRun> runs(todo.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < todo.size();)
      runs[i] = weave::test::run_chromium(todo[i].second, s / ("chromium-" + todo[i].first),
                                          todo[i].first == "dome" ? 2400 : 900);  // the docs' picture: the whole page
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  fs::create_directories("screenshots");
  for (std::size_t i = 0; i < todo.size(); ++i) {
    check_renders(weave::test::page_run(runs[i]), todo[i].first);
    fs::copy_file(s / ("chromium-" + todo[i].first) / "screenshot.png", fs::path("screenshots") / (todo[i].first + ".png"),
                  fs::copy_options::overwrite_existing);
  }
}

TEST_CASE("cli export: any W-code -> WIF, jacquard and page beside it, or only the files named", "[exports][cli][chromium]") {
  Scratch s;
  fs::copy_file(weave::test::data_path("acceptance/knit/sample2.wcode"), s / "cap.wcode");
  fs::copy_file(weave::test::data_path("acceptance/knit/sample2.knit"), s / "cap.knit");
  Run r = run_weave(s, "export cap.wcode");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out == "cap.wif\ncap.jacquard.png\ncap.html\n");
  const auto rows = weave::test::rows_from(weave::wcode::load_wcode((s / "cap.wcode").string()));
  weave::test::check_wif(slurp(s / "cap.wif"), rows);
  weave::test::check_jacquard(slurp(s / "cap.jacquard.png"), rows);
  const std::string html = slurp(s / "cap.html");
  CHECK(html.find("Written by weave export from cap.wcode") != std::string::npos);
  CHECK(html.find("id=\"knit-map\"><img") != std::string::npos);  // the .knit beside it
  CHECK(html.find("a dry run on the simulator") != std::string::npos);
  check_page_renders(s / "cap.html", s);

  Scratch only;
  fs::copy_file(weave::test::data_path("acceptance/knit/sample1.wcode"), only / "job.wcode");
  r = run_weave(only, "export job.wcode --wif sub/j.wif -q");
  CHECK(r.code == 0);
  CHECK(r.out.empty());
  CHECK(fs::exists(only / "sub/j.wif"));
  CHECK_FALSE(fs::exists(only / "job.html"));
  CHECK_FALSE(fs::exists(only / "job.jacquard.png"));
}

TEST_CASE("cli export: bad input is a located error and writes nothing", "[exports][cli]") {
  Scratch s;
  weave::test::spit(s / "bad.wcode", "A\nB01\nC1\nD0\nE\n");
  Run r = run_weave(s, "export bad.wcode");
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("bad.wcode:3:"));
  CHECK(s.entries() == 3);  // bad.wcode and the captured output
  fs::copy_file(weave::test::data_path("acceptance/knit/sample1.wcode"), s / "job.wcode");
  fs::copy_file(weave::test::data_path("acceptance/knit/sample2.knit"), s / "other.knit");
  r = run_weave(s, "export job.wcode --knit other.knit");
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("other.knit: error: this knitting map"));
  weave::test::spit(s / "job.report.json", "{\"warps\": []}");
  r = run_weave(s, "export job.wcode --html page.html");  // a report beside that is not this job's: a warning
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("job.report.json: warning: ignoring this report"));
  r = run_weave(s, "export job.wcode --report job.report.json --html page2.html");
  CHECK(r.code == 1);
  CHECK_FALSE(fs::exists(s / "page2.html"));
  r = run_weave(s, "export - < job.wcode");  // stdin: the outputs must be named
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("name the outputs"));
  r = run_weave(s, "export - --wif stdin.wif -q < job.wcode");
  CHECK(r.code == 0);
  CHECK(fs::exists(s / "stdin.wif"));
  r = run_weave(s, "export job.wcode --wif job.wcode/x.wif");
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("x.wif"));
}

TEST_CASE("page: a resource from outside is refused and reported, so a page that loads one fails", "[exports][chromium]") {
  Scratch s;
  fs::copy_file(weave::test::data_path("acceptance/knit/sample3.wcode"), s / "job.wcode");
  REQUIRE(run_weave(s, "export job.wcode --html job.html -q").code == 0);
  std::string html = slurp(s / "job.html");
  const auto at = html.find("<h2>Summary</h2>");
  REQUIRE(at != std::string::npos);
  html.insert(at, "<img src=\"http://127.0.0.1:9/x.png\">");
  weave::test::spit(s / "tampered.html", html);
  const weave::test::PageRun r = weave::test::open_in_chromium(s / "tampered.html", s);
  CHECK(r.status == "error");
  CHECK_THAT(r.status_text, Catch::Contains("refused http://127.0.0.1:9/x.png"));
  CHECK(r.console.size() == 1);  // the browser's own report of the refusal
}
