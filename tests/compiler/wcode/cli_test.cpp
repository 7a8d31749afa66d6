// End-to-end tests of `weave knit2wcode` and `weave check`: exit codes 0/1/2, stdout bytes, files written.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "data_path.hpp"
#include "test_files.hpp"

namespace fs = std::filesystem;

namespace {

using weave::test::Scratch;
using weave::test::slurp;
using weave::test::spit;

struct Run {
  int code = -1;
  std::string out, err;
};

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `weave ARGS` (args already shell-quoted where needed) in `cwd`.
Run run_weave(const Scratch& s, const std::string& args) {
  const std::string cmd = "cd " + quoted(s.dir.string()) + " && " + quoted(weave::test::weave_exe()) + " " + args +
                          " >" + quoted((s / ".out").string()) + " 2>" + quoted((s / ".err").string());
  int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(s / ".out");
  r.err = slurp(s / ".err");
  return r;
}

std::string acceptance(const std::string& name) { return weave::test::data_path("acceptance/knit/" + name); }

}  // namespace

TEST_CASE("cli knit2wcode: --strict reproduces the acceptance W-code on stdout", "[cli]") {
  Scratch s;
  for (const char* name : {"sample1", "sample2", "sample3"}) {
    Run r = run_weave(s, "knit2wcode --strict " + quoted(acceptance(std::string(name) + ".knit")));
    CHECK(r.code == 0);
    CHECK(r.err.empty());
    CHECK(r.out == slurp(acceptance(std::string(name) + ".wcode")));
  }
}

TEST_CASE("cli knit2wcode: extended output to a file, then weave check accepts it", "[cli]") {
  Scratch s;
  fs::copy_file(acceptance("sample2.knit"), s / "cap.knit");
  Run r = run_weave(s, "knit2wcode cap.knit -o cap.wcode");
  REQUIRE(r.code == 0);
  CHECK(r.out.empty());
  const std::string ext = slurp(s / "cap.wcode");
  CHECK(ext.rfind("@wcode version=1\n@job piece=cap source=cap.knit\n@machine name=prototype warps=100", 0) == 0);
  Run c = run_weave(s, "check cap.wcode");
  CHECK(c.code == 0);
  // The first line is the validator's; the runtime's dry run follows.
  CHECK_THAT(c.out, Catch::StartsWith("cap.wcode: ok: 25 rows x 19 warps (machine limit 100 warps, from @machine at "
                                      "line 3)\ncap.wcode: dry run: 25 rows"));
  CHECK(run_weave(s, "check -q cap.wcode").out.empty());
  // The strict form of the same map is the extended one without its non A-E lines.
  Run strict = run_weave(s, "knit2wcode --strict cap.knit");
  std::istringstream in(ext);
  std::string line, dropped;
  while (std::getline(in, line))
    if (!line.empty() && line[0] >= 'A' && line[0] <= 'E') dropped += line + "\n";
  CHECK(strict.out == dropped);
}

TEST_CASE("cli knit2wcode: an invalid map exits 1 with located rule errors and writes nothing", "[cli]") {
  Scratch s;
  spit(s / "bad.knit", "; two rows the same way\n>>>\n>>>\n");
  Run r = run_weave(s, "knit2wcode bad.knit -o out.wcode --png out.png");
  CHECK(r.code == 1);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::StartsWith("bad.knit:2:1: error: rule 3 (consecutive rows alternate direction): row 2"));
  CHECK_THAT(r.err, Catch::Contains("bad.knit:2:1: error: rule 4"));
  CHECK(!fs::exists(s / "out.wcode"));
  CHECK(!fs::exists(s / "out.png"));
  spit(s / "garbage.knit", std::string("\x7f"
                                       "ELF\0\0",
                                       6));
  Run g = run_weave(s, "knit2wcode garbage.knit");
  CHECK(g.code == 1);
  CHECK_THAT(g.err, Catch::StartsWith("garbage.knit:1:1: error: not a text file"));
  Run missing = run_weave(s, "knit2wcode nowhere.knit");
  CHECK(missing.code == 1);
  CHECK_THAT(missing.err, Catch::StartsWith("nowhere.knit: error: cannot read knitting chart: it does not exist"));
}

TEST_CASE("cli knit2wcode: --png writes one picture, or two into a folder", "[cli][png]") {
  Scratch s;
  fs::copy_file(acceptance("sample1.knit"), s / "s1.knit");
  Run r = run_weave(s, "knit2wcode s1.knit --strict -o s1.wcode --png s1.png");
  REQUIRE(r.code == 0);
  CHECK(slurp(s / "s1.png").rfind("\x89PNG\r\n\x1a\n", 0) == 0);
  fs::create_directory(s / "pics");
  REQUIRE(run_weave(s, "knit2wcode s1.knit -o s1.wcode --png pics").code == 0);
  CHECK(fs::exists(s / "pics" / "s1.knit.png"));
  CHECK(fs::exists(s / "pics" / "s1.weave.png"));
  for (const auto& e : fs::directory_iterator(s.dir))  // no temporary files left behind
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("cli knit2wcode: missing output folders are created, as weave compile -o does", "[cli][png]") {
  Scratch s;
  fs::copy_file(acceptance("sample1.knit"), s / "s1.knit");
  Run r = run_weave(s, "knit2wcode s1.knit --png newdir/ -o out.wcode");
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  CHECK(slurp(s / "out.wcode").rfind("@wcode version=1\n", 0) == 0);
  CHECK(slurp(s / "newdir" / "s1.knit.png").rfind("\x89PNG", 0) == 0);
  CHECK(slurp(s / "newdir" / "s1.weave.png").rfind("\x89PNG", 0) == 0);
  Run deep = run_weave(s, "knit2wcode s1.knit --strict --png a/b/pic.png -o c/d/out.wcode");
  CHECK(deep.code == 0);
  CHECK(slurp(s / "c" / "d" / "out.wcode") == slurp(acceptance("sample1.wcode")));
  CHECK(fs::is_regular_file(s / "a" / "b" / "pic.png"));
}

TEST_CASE("cli knit2wcode: outputs are all or nothing", "[cli][png]") {
  Scratch s;
  fs::copy_file(acceptance("sample1.knit"), s / "s1.knit");
  spit(s / "plain", "a file, not a folder\n");
  const auto before = s.entries();
  // The pictures cannot go under a file: no W-code, no new folder, no temporary is left.
  Run r = run_weave(s, "knit2wcode s1.knit -o newdir/out.wcode --png plain/pics/");
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::StartsWith("plain/pics/s1.knit.png: error: cannot create the folder plain:") ||
                        Catch::StartsWith("plain/pics/s1.knit.png: error: cannot create the folder plain/pics:"));
  CHECK(!fs::exists(s / "newdir"));
  CHECK(s.entries() == before + 2);  // the run's ".out" and ".err" aside, nothing new
  // The same with the W-code on stdout: nothing is printed when a file fails.
  Run o = run_weave(s, "knit2wcode s1.knit --png plain/x.png");
  CHECK(o.code == 1);
  CHECK(o.out.empty());
  CHECK_THAT(r.err, Catch::Contains("a file is in the way: choose another path"));
  Run under = run_weave(s, "knit2wcode s1.knit -o plain/x.wcode");
  CHECK(under.code == 1);
  CHECK_THAT(under.err, Catch::Contains("note: a part of plain is a file, not a folder; choose another path"));
  // Standard output that cannot be written (a full device) is located and gets a fix; no file is left.
  if (fs::exists("/dev/full")) {
    const std::string cmd = "cd " + quoted(s.dir.string()) + " && " + quoted(weave::test::weave_exe()) +
                            " knit2wcode s1.knit --png full.png >/dev/full 2>full.err";
    const int status = std::system(cmd.c_str());
    CHECK((WIFEXITED(status) ? WEXITSTATUS(status) : -1) == 1);
    const std::string err = slurp(s / "full.err");
    CHECK_THAT(err, Catch::StartsWith("<stdout>: error: cannot write the W-code to standard output: "));
    CHECK_THAT(err, Catch::Contains("write it to a file with -o FILE instead"));
    CHECK(!fs::exists(s / "full.png"));
    fs::remove(s / "full.err");
  }
  // An existing output is kept as it was.
  spit(s / "keep.wcode", "old\n");
  CHECK(run_weave(s, "knit2wcode s1.knit -o keep.wcode --png plain/x.png").code == 1);
  CHECK(slurp(s / "keep.wcode") == "old\n");
  // One file named as two outputs is refused before anything is written.
  Run same = run_weave(s, "knit2wcode s1.knit -o same.png --png ./same.png");
  CHECK(same.code == 1);
  CHECK_THAT(same.err, Catch::Contains("this file is also the output same.png; give each output its own name"));
  CHECK(!fs::exists(s / "same.png"));
  for (const auto& e : fs::directory_iterator(s.dir))
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("cli knit2wcode: a map wider than the machine warns", "[cli]") {
  Scratch s;
  spit(s / "wide.knit", std::string(120, '>') + "\n");
  Run r = run_weave(s, "knit2wcode wide.knit -o wide.wcode");
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("warning: the weaving map needs 121 warps but the machine has 100"));
  CHECK(run_weave(s, "check wide.wcode").code == 1);
  CHECK(run_weave(s, "check wide.wcode --machine-warps 121").code == 0);
  Run w = run_weave(s, "knit2wcode wide.knit --machine-warps 121 -o wide.wcode");
  CHECK(w.err.empty());
  CHECK(run_weave(s, "check wide.wcode").code == 0);
}

TEST_CASE("cli check: malformed W-code exits 1 with FILE:LINE:COL, the line and a caret", "[cli]") {
  Scratch s;
  spit(s / "bad.wcode", "A\nB0110\nC1010\nD0\n");
  Run r = run_weave(s, "check bad.wcode");
  CHECK(r.code == 1);
  CHECK(r.out.empty());
  CHECK(r.err ==
        "bad.wcode:3:3: error: warp 2 lifted by the B at line 2 but held here (C bit 0); a held warp (blue) stays "
        "down, a lifted one (magenta) is released: set its bit to 0 in the B or to 1 in one of the row's C lines\n  C1010\n    ^\n"
        "bad.wcode:4: error: the job does not end with E; add a line 'E' after the last row\n  D0\n");
  // A stitch height beyond the machine's maximum is the @stitch line's error, not "at most 0 C lines" (review14).
  spit(s / "over.wcode", "@machine warps=2 height_min_mm=0.5 height_max_mm=1\n@stitch width_mm=2 height_mm=2\nA\nB01\n"
                         "C11\nC01\nD0\nE\n");
  Run over = run_weave(s, "check over.wcode");
  CHECK(over.code == 1);
  CHECK_THAT(over.err, Catch::Contains("over.wcode:2:1: error: @stitch height_mm=2 is outside machine"));
  CHECK_THAT(over.err, !Catch::Contains("at most 0 C lines"));
  spit(s / "empty.wcode", "");
  CHECK(run_weave(s, "check empty.wcode").code == 1);
  // One row of one warp is counted in the singular.
  spit(s / "one.wcode", "A\nB1\nC1\nD0\nE\n");
  Run one = run_weave(s, "check one.wcode --machine-warps 1");
  CHECK(one.code == 0);
  CHECK_THAT(one.out, Catch::StartsWith("one.wcode: ok: 1 row x 1 warp (machine limit 1 warp, from --machine-warps)\n"));
  spit(s / "crlf.wcode", "A\r\nB01\r\nC11\r\nD0\r\nE\r\n");
  CHECK(run_weave(s, "check crlf.wcode").code == 0);
}

TEST_CASE("cli check: rows that repeat C in a file with no @machine height range are judged against the prototype's, "
          "said in a note (tidy12)",
          "[cli][releases]") {
  Scratch s;
  // Two C lines of the prototype's 2 mm: within its 4 mm; the note names what it was judged against.
  spit(s / "two.wcode", "A\nB01\nC11\nC01\nD0\nE\n");
  Run two = run_weave(s, "check two.wcode");
  INFO(two.err);
  CHECK(two.code == 0);
  CHECK_THAT(two.out, Catch::StartsWith("two.wcode: ok: 1 row x 2 warps"));
  CHECK_THAT(two.err, Catch::StartsWith("two.wcode:4:1: note: the row that starts at line 2 repeats C and the file gives "
                                        "no @machine height_max_mm= and @stitch height_mm=: it is judged as `weave run` "
                                        "without --profile judges it, with the prototype's default for that: C lines x "
                                        "2 mm within height_max_mm=4"));
  CHECK(run_weave(s, "check -q two.wcode").err.empty());  // -q: no notes
  // Three: 6 mm, a located error at the third C, exit 1.
  spit(s / "three.wcode", "A\nB01\nC11\nC01\nC01\nD0\nE\n");
  Run three = run_weave(s, "check three.wcode");
  CHECK(three.code == 1);
  CHECK(three.out.empty());
  CHECK_THAT(three.err, Catch::Contains("three.wcode:5:1: error: 3 C lines in the row that starts at line 2 release 3 x 2 mm "
                                        "= 6 mm a row, beyond the machine's height_max_mm=4 (the prototype's default; the "
                                        "file has no @machine height_max_mm)"));
  CHECK_THAT(three.err, Catch::Contains("\n  C01\n  ^\n"));
  // The same file in --json: ok false, the note and the error among the diagnostics.
  Run json = run_weave(s, "check --json three.wcode");
  CHECK(json.code == 1);
  CHECK_THAT(json.out, Catch::Contains("\"ok\": false") && Catch::Contains("\"severity\": \"note\"") &&
                           Catch::Contains("height_max_mm=4 (the prototype's default"));
}

TEST_CASE("cli check: a recipe is checked by the front end, located errors exit 1", "[cli]") {
  Scratch s;
  spit(s / "ok.weave",
       "import \"materials\"\npiece dome {\n  surface = hemisphere(radius = 40 mm)\n  stitch = 2 mm by 1 mm\n"
       "  warp = cotton\n  weft = cotton\n}\n");
  Run ok = run_weave(s, "check ok.weave");
  CHECK(ok.code == 0);
  CHECK_THAT(ok.out, Catch::StartsWith("ok.weave: ok: recipe, 1 piece (dome), machine prototype;"));
  // A W-code check would call this "a W-code line is one of A-E"; the recipe gets the front end's own error.
  spit(s / "typo.weave",
       "import \"materials\"\npiece dome {\n  surface = hemisphere(radius = 40 mm)\n  stich = 2 mm by 1 mm\n"
       "  warp = cotton\n  weft = cotton\n}\n");
  Run typo = run_weave(s, "check typo.weave");
  CHECK(typo.code == 1);
  CHECK(typo.out.empty());
  CHECK_THAT(typo.err, Catch::StartsWith("typo.weave:4:3: error:"));
  CHECK_THAT(typo.err, Catch::Contains("stitch"));
  CHECK_THAT(typo.err, !Catch::Contains("A-E"));
  Run json = run_weave(s, "check typo.weave --json");
  CHECK(json.code == 1);
  CHECK_THAT(json.out, Catch::Contains("\"kind\": \"recipe\""));
  // Options of the other kind of file are usage errors.
  CHECK(run_weave(s, "check ok.weave --machine-warps 10").code == 2);
  spit(s / "one.wcode", "A\nB1\nC1\nD0\nE\n");
  CHECK(run_weave(s, "check one.wcode --stdlib .").code == 2);
}

TEST_CASE("cli: bad usage exits 2, --help exits 0", "[cli]") {
  Scratch s;
  CHECK(run_weave(s, "check").code == 2);
  CHECK(run_weave(s, "knit2wcode").code == 2);
  CHECK(run_weave(s, "knit2wcode a.knit --bogus").code == 2);
  CHECK(run_weave(s, "check a.wcode --machine-warps 0").code == 2);
  Run h = run_weave(s, "knit2wcode --help");
  CHECK(h.code == 0);
  CHECK_THAT(h.out, Catch::Contains("--strict") && Catch::Contains("--png") && Catch::Contains("-o"));
  CHECK(run_weave(s, "check --help").code == 0);
}

TEST_CASE("cli: an unknown subcommand is named, with the list of commands, exit 2", "[cli]") {
  Scratch s;
  // Every subcommand, in the order weave registers them.
  const std::string commands = "knit2wcode, check, compile, run, repl, mcu-emulator, export, fmt, predict, watch, lsp";
  const std::string want = "weave: unknown command `bogus`; commands: " + commands + " (see weave --help)\n";
  Run r = run_weave(s, "bogus");
  CHECK(r.code == 2);
  CHECK(r.out.empty());
  CHECK(r.err == want);
  CHECK(run_weave(s, "bogus map.knit -o x").err == want);
  CHECK(run_weave(s, "--version bogus").code == 2);
  // A near miss of a real command is not taken for it.
  CHECK_THAT(run_weave(s, "chek a.wcode").err, Catch::StartsWith("weave: unknown command `chek`"));
  // No subcommand at all: the list of commands, exit 2; real commands still work.
  Run none = run_weave(s, "");
  CHECK(none.code == 2);
  CHECK(none.err == "weave: a command is required; commands: " + commands + " (see weave --help)\n");
  CHECK(run_weave(s, "check --help").code == 0);
  CHECK(run_weave(s, "--version").code == 0);
}

TEST_CASE("cli: a directory given as input is refused", "[cli]") {
  Scratch s;
  fs::create_directory(s / "d");
  Run c = run_weave(s, "check d");
  CHECK(c.code == 1);
  CHECK(c.err == "d: error: cannot read W-code: it is a folder, not a file\n");
  CHECK(run_weave(s, "knit2wcode d").code == 1);
}

TEST_CASE("cli: '-' reads standard input", "[cli]") {
  Scratch s;
  spit(s / "m.knit", "<<\n>>\n");
  Run k = run_weave(s, "knit2wcode --strict - < m.knit");
  CHECK(k.code == 0);
  CHECK(k.out == "A\nB010\nC111\nD1\nB101\nC111\nD0\nB010\nC111\nD1\nE\n");
  spit(s / "w.wcode", k.out);
  Run c = run_weave(s, "check - < w.wcode");
  CHECK(c.code == 0);
  CHECK_THAT(c.out, Catch::StartsWith("<stdin>: ok: 3 rows x 3 warps (machine limit 100 warps, from the prototype's "
                                      "default)\n<stdin>: dry run: 3 rows"));
  spit(s / "bad.wcode", "A\nB2\n");
  Run b = run_weave(s, "check - < bad.wcode");
  CHECK(b.code == 1);
  CHECK_THAT(b.err, Catch::Contains("<stdin>:2:2: error: '2' in the bits of B"));
}
