// weave::watch as a library: which pieces a round compiles, what a failed round leaves, and what the server refuses.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "slurp.hpp"
#include "watch_support.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/watch/folder_watch.hpp"
#include "weave/watch/incremental.hpp"
#include "weave/watch/server.hpp"

using namespace weave;
using test::TempDir;
using test::slurp;

namespace {

using Names = std::vector<std::string>;

watch::IncrementalCompiler compiler_for(const TempDir& dir) {
  lang::LoadOptions load;
  load.stdlib_dir = test::source_path("stdlib");
  pipeline::CompileOptions compile;
  compile.output_dir = dir.file("out");
  return watch::IncrementalCompiler(dir.file("two.weave"), load, compile);
}

void edit(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = slurp(path);
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  diag::write_file_atomic(path, text);
}

}  // namespace

TEST_CASE("watch rounds: only the pieces whose inputs changed are compiled again", "[watch]") {
  TempDir dir("watch-rounds");
  test::write_two_pieces(dir.path().string());
  watch::IncrementalCompiler c = compiler_for(dir);

  const watch::Round first = c.run();
  INFO(first.diagnostics.str());
  REQUIRE(first.ok);
  CHECK(first.generation == 1);
  CHECK(first.compiled == Names{"chart", "second"});
  CHECK(first.reused.empty());
  CHECK(std::find(first.inputs.begin(), first.inputs.end(), dir.file("chart.knit")) != first.inputs.end());
  const std::string chart_wcode = slurp(dir.file("out/chart.wcode"));
  REQUIRE(!chart_wcode.empty());

  SECTION("nothing changed: nothing is compiled") {
    const watch::Round again = c.run();
    CHECK(again.ok);
    CHECK(again.compiled.empty());
    CHECK(again.reused == Names{"chart", "second"});
  }
  SECTION("an edit inside one piece compiles that piece only") {
    edit(dir.file("two.weave"), "  weft    = cotton\n", "  weft    = steel_wire\n");
    const watch::Round r = c.run();
    INFO(r.diagnostics.str());
    REQUIRE(r.ok);
    CHECK(r.generation == 2);
    CHECK(r.compiled == Names{"second"});
    CHECK(r.reused == Names{"chart"});
    CHECK_THAT(slurp(dir.file("out/second.report.json")), Catch::Contains("steel_wire"));
    CHECK(slurp(dir.file("out/chart.wcode")) == chart_wcode);
  }
  SECTION("a line added above a piece moves its diagnostics: it is compiled again") {
    edit(dir.file("two.weave"), "  weft    = conductive_copper\n", "  weft    = conductive_copper\n\n");
    const watch::Round r = c.run();
    REQUIRE(r.ok);
    CHECK(r.compiled == Names{"chart", "second"});
  }
  SECTION("an edit of the chart both pieces read compiles both") {
    diag::write_file_atomic(dir.file("chart.knit"), slurp(dir.file("chart.knit")) + "\n");
    const watch::Round r = c.run();
    INFO(r.diagnostics.str());
    REQUIRE(r.ok);
    CHECK(r.compiled == Names{"chart", "second"});
  }
  SECTION("a failed round writes nothing, says what failed, and the next good one compiles the piece") {
    edit(dir.file("two.weave"), "  weft    = cotton\n", "  weft    = linen\n");
    const watch::Round bad = c.run();
    CHECK_FALSE(bad.ok);
    CHECK(bad.generation == 1);
    CHECK_THAT(bad.diagnostics.str(), Catch::Contains("two.weave:14:13: error: unknown material `linen`"));
    CHECK(slurp(dir.file("out/chart.wcode")) == chart_wcode);
    CHECK(bad.inputs == first.inputs);  // the error is in the recipe, already an input
    edit(dir.file("two.weave"), "  weft    = linen\n", "  weft    = steel_wire\n");
    const watch::Round good = c.run();
    REQUIRE(good.ok);
    CHECK(good.generation == 2);
    CHECK(good.compiled == Names{"second"});
  }
}

TEST_CASE("watch rounds: a bug in the shape prediction writes the piece's other outputs, says so, and the rounds go on",
          "[watch]") {
  TempDir dir("watch-prediction-bug");
  test::write_two_pieces(dir.path().string());
  lang::LoadOptions load;
  load.stdlib_dir = test::source_path("stdlib");
  pipeline::CompileOptions compile;
  compile.output_dir = dir.file("out");
  // No input makes the prediction break an invariant: `second` is compiled as compile() would
  // compile it, then thrown as compile() throws such a bug (with what it made, written nowhere yet).
  bool broken = true;
  const std::string bug = "piece second: the shape prediction failed: an internal error, a bug in weave: assertion `x` failed";
  watch::IncrementalCompiler c(dir.file("two.weave"), load, compile,
                               [&](const lang::Recipe& recipe, const pipeline::CompileOptions& options, bool write) {
                                 pipeline::CompileResult made = pipeline::compile(recipe, options, write);
                                 if (broken && options.piece == "second")
                                   throw pipeline::PredictionInternalError(bug, std::move(made));
                                 return made;
                               });
  const watch::Round first = c.run();
  INFO(first.diagnostics.str());
  REQUIRE(first.ok);
  CHECK(first.generation == 1);
  CHECK(first.compiled == Names{"chart", "second"});
  CHECK(first.internal_error == bug);
  CHECK_FALSE(slurp(dir.file("out/second.wcode")).empty());
  CHECK_FALSE(slurp(dir.file("out/chart.wcode")).empty());

  // Another piece edited: `second` is kept, and still said to have met the bug.
  edit(dir.file("two.weave"), "  weft    = conductive_copper\n", "  weft    = steel_wire\n");
  const watch::Round kept = c.run();
  REQUIRE(kept.ok);
  CHECK(kept.compiled == Names{"chart"});
  CHECK(kept.reused == Names{"second"});
  CHECK(kept.internal_error == bug);

  // Fixed (here: the prediction no longer breaks) and `second` edited: the bug is gone.
  broken = false;
  edit(dir.file("two.weave"), "  weft    = cotton\n", "  weft    = steel_wire\n");
  const watch::Round fixed = c.run();
  REQUIRE(fixed.ok);
  CHECK(fixed.compiled == Names{"second"});
  CHECK(fixed.internal_error.empty());
  CHECK_THAT(slurp(dir.file("out/second.report.json")), Catch::Contains("steel_wire"));
}

TEST_CASE("watch fingerprints: another piece's text does not count, this one's and its chart's do", "[watch]") {
  TempDir dir("watch-fingerprint");
  test::write_two_pieces(dir.path().string());
  lang::LoadOptions load;
  load.stdlib_dir = test::source_path("stdlib");
  const auto prints = [&] {
    const lang::Recipe r = lang::load_recipe(dir.file("two.weave"), load);
    return std::pair{watch::piece_fingerprint(r, r.pieces[0]), watch::piece_fingerprint(r, r.pieces[1])};
  };
  const auto before = prints();
  edit(dir.file("two.weave"), "  weft    = cotton\n", "  weft    = steel_wire\n");
  const auto after = prints();
  CHECK(after.first == before.first);
  CHECK(after.second != before.second);
  diag::write_file_atomic(dir.file("chart.knit"), slurp(dir.file("chart.knit")) + "\n");
  CHECK(prints().first != after.first);
}

TEST_CASE("watch server: paths that leave the folder are refused", "[watch][serve]") {
  TempDir dir("watch-serve");
  const std::string root = dir.file("out");
  std::filesystem::create_directories(root + "/sub");
  diag::write_file_atomic(root + "/page.html", "<html><body><p>piece</p></body></html>\n");
  diag::write_file_atomic(root + "/sub/a.wcode", "W-code\n");
  diag::write_file_atomic(dir.file("secret.txt"), "secret\n");
  std::filesystem::create_symlink(dir.file("secret.txt"), root + "/leak.txt");
  std::filesystem::create_directory_symlink(dir.path(), root + "/up");
  std::filesystem::create_symlink("sub/a.wcode", root + "/inside.wcode");
  watch::Server server(root, "127.0.0.1", 0);
  REQUIRE(server.port() > 0);
  CHECK(server.url() == "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  const auto status = [&](const std::string& target) { return test::http_status(test::http_get(server.port(), target)); };

  CHECK(status("/sub/a.wcode") == 200);
  CHECK(status("/inside.wcode") == 200);  // a link that stays inside
  CHECK(status("/nothing.html") == 404);
  for (const char* target : {"/../secret.txt", "/sub/../../secret.txt", "/..%2fsecret.txt", "/..%2Fsecret.txt",
                             "/..%5csecret.txt", "/..%5Csecret.txt", "/sub%2fa.wcode", "/%2e%2e/secret.txt",
                             "/..\\secret.txt", "//etc/passwd", "/%2fetc/passwd", "/page.html%00.png", "/leak.txt",
                             "/up/secret.txt", "/./page.html", "/%zz"}) {
    INFO(target);
    CHECK(status(target) == 403);
  }
  const int absolute = status("http://127.0.0.1/../secret.txt");
  CHECK((absolute == 403 || absolute == 404 || absolute == 400));
  for (const char* target : {"/../secret.txt", "/leak.txt", "/up/secret.txt"})
    CHECK_THAT(test::http_get(server.port(), target), !Catch::Contains("secret\n"));
}

TEST_CASE("watch server: pages get the reload script, the file on disk stays as written", "[watch][serve]") {
  TempDir dir("watch-inject");
  const std::string page = "<html><body><p>piece</p></body></html>\n";
  diag::write_file_atomic(dir.file("page.html"), page);
  watch::Server server(dir.path().string(), "127.0.0.1", 0);
  server.announce({3, true, ""});
  const std::string answer = test::http_get(server.port(), "/page.html");
  CHECK(test::http_status(answer) == 200);
  CHECK_THAT(answer, Catch::Contains("<p>piece</p><script id=\"weave-watch-reload\">(() => {\n  const loaded = 3;"));
  CHECK_THAT(answer, Catch::EndsWith("</script>\n</body></html>\n"));
  CHECK(slurp(dir.file("page.html")) == page);
  CHECK_THAT(test::http_get(server.port(), "/"), Catch::Contains("<a href=\"/page.html\">page.html</a>"));
  CHECK(watch::inject_reload("no body", 1).rfind("no body<script", 0) == 0);
  CHECK_THAT(watch::inject_reload("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'\">", 1),
             Catch::StartsWith("<meta http-equiv=\"Content-Security-Policy\" content=\"connect-src 'self'; default-src 'none'\">"));
}

TEST_CASE("watch server: /events sends the status on connect and after every announce", "[watch][serve]") {
  TempDir dir("watch-events");
  watch::Server server(dir.path().string(), "127.0.0.1", 0);
  server.announce({1, true, ""});
  test::EventStream events(server.port(), "/events");
  REQUIRE(events.read_until("event: compiled\ndata: {\"generation\":1,\"message\":\"\",\"ok\":true}\n\n"));
  CHECK_THAT(events.seen(), Catch::StartsWith("HTTP/1.1 200 OK") && Catch::Contains("Content-Type: text/event-stream"));
  server.announce({1, false, "two.weave:3:1: error: bad"});
  REQUIRE(events.read_until("data: {\"generation\":1,\"message\":\"two.weave:3:1: error: bad\",\"ok\":false}\n\n"));
  server.announce({2, true, ""});
  REQUIRE(events.read_until("data: {\"generation\":2,\"message\":\"\",\"ok\":true}\n\n"));
  // A round whose prediction met a bug: written (ok), the bug beside the diagnostics for the page's banner.
  server.announce({3, true, "", "piece p: the shape prediction failed"});
  CHECK(events.read_until("data: {\"bug\":\"piece p: the shape prediction failed\",\"generation\":3,\"message\":\"\",\"ok\":true}\n\n"));
}

TEST_CASE("folder watch: saves in place, by rename and in another folder are seen, other files and a stop are not changes", "[watch]") {
  TempDir dir("watch-folders");
  std::filesystem::create_directories(dir.file("meshes"));
  const std::string recipe = dir.file("r.weave"), mesh = dir.file("meshes/m.obj");
  diag::write_file_atomic(recipe, "a\n");
  diag::write_file_atomic(mesh, "v 0 0 0\n");
  watch::FolderWatch w;
  w.set_files({recipe, mesh});

  // The kernel queues the events: wait() finds them however late it is called.
  diag::write_file_atomic(dir.file("r.weave.swp"), "junk\n");  // another file of the folder
  diag::write_file_atomic(recipe, "b\n");                      // a new file renamed over it
  CHECK(w.wait(-1) == Names{watch::watch_name(recipe)});
  std::FILE* f = std::fopen(mesh.c_str(), "a");  // written in place
  REQUIRE(f);
  std::fputs("v 1 0 0\n", f);
  std::fclose(f);
  CHECK(w.wait(-1) == Names{watch::watch_name(mesh)});
  diag::write_file_atomic(recipe, "c\n");
  diag::write_file_atomic(mesh, "v 2 0 0\n");
  CHECK(w.wait(-1) == Names{watch::watch_name(mesh), watch::watch_name(recipe)});  // one burst, one change

  int stop[2];
  REQUIRE(::pipe(stop) == 0);
  REQUIRE(::write(stop[1], "x", 1) == 1);
  CHECK(w.wait(stop[0]).empty());
  ::close(stop[0]);
  ::close(stop[1]);

  w.set_files({recipe});  // the mesh's folder is no longer watched
  diag::write_file_atomic(mesh, "v 3 0 0\n");
  diag::write_file_atomic(recipe, "d\n");
  CHECK(w.wait(-1) == Names{watch::watch_name(recipe)});
}

TEST_CASE("watch rounds: a new import with a mistake in it is watched, so that its fix starts a round", "[watch]") {
  TempDir dir("watch-new-import");
  test::write_two_pieces(dir.path().string());
  watch::IncrementalCompiler c = compiler_for(dir);
  REQUIRE(c.run().ok);
  diag::write_file_atomic(dir.file("mine.weave"), "material mine : cotton {\n  colour = \"#ff0000\"\n}\n");
  edit(dir.file("two.weave"), "import \"materials\"\n", "import \"materials\"\nimport \"mine.weave\"\n");
  const watch::Round bad = c.run();
  INFO(bad.diagnostics.str());
  CHECK_FALSE(bad.ok);
  CHECK_THAT(bad.diagnostics.str(), Catch::StartsWith(dir.file("mine.weave") + ":2:3: error: "));
  CHECK(std::find(bad.inputs.begin(), bad.inputs.end(), dir.file("mine.weave")) != bad.inputs.end());
}
