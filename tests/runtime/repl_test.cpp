// Tests of the REPL: commands in process, scripted through stdin, and on a real terminal under tmux.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "data_path.hpp"
#include "job_builder.hpp"
#include "process.hpp"
#include "temp_dir.hpp"
#include "tmux.hpp"
#include "weave/runtime/repl.hpp"

using namespace weave;
using weave::test::ProgramBuilder;
using weave::test::TempDir;

namespace {

/// Runs REPL lines in process; returns what it printed (stdout and stderr interleaved).
struct Session {
  hal::Profile profile = [] {
    hal::Profile p = hal::Profile::prototype();
    p.warps = 8;
    return p;
  }();
  hal::SimMachine machine{profile};
  std::FILE* out = std::tmpfile();
  runtime::Repl repl;
  explicit Session(std::optional<runtime::Job> job) : repl(std::move(job), machine, out, out, false) {}
  ~Session() { std::fclose(out); }
  std::string run(const std::string& line) {
    const long start = std::ftell(out);
    repl.execute(line);
    std::fflush(out);
    std::fseek(out, start, SEEK_SET);
    std::string text;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, out)) > 0;) text.append(buf, n);
    std::fseek(out, 0, SEEK_END);
    return text;
  }
};

runtime::Job small_job(const hal::Profile& p) {
  return runtime::plan(ProgramBuilder()
                           .A()
                           .rows(3, 8)
                           .directive("inlay", {{"material", "fibre"}})
                           .rows(3, 8, 1)
                           .E()
                           .program(),
                       p);
}

}  // namespace

TEST_CASE("repl: a row that repeats C is stepped whole and shown with its release counts (mrel11)", "[runtime][repl][releases]") {
  Session s(std::nullopt);
  // Row 1: warps 1-8 released, 7 and 8 twice more (three C lines); row 2 one C.
  Session js(runtime::plan(ProgramBuilder()
                               .directive("stitch", {{"height_mm", "1"}})
                               .A().B("01010101").C("11111111").C("00000011").C("00000011").D(0)
                               .B("10101010").C("11111111").D(1)
                               .E()
                               .program(),
                           s.profile));
  CHECK_THAT(js.run("show"), Catch::Contains("-> .^.^.^33") && Catch::Contains("<- ^.^.^.^."));
  CHECK_THAT(js.run("step 1"), Catch::Contains("row 1/2"));
  const auto paid = js.machine.state().paid_out_mm;
  CHECK(paid[0] == Approx(1.0));
  CHECK(paid[6] == Approx(3.0));
  CHECK(paid[7] == Approx(3.0));
  // A lifted warp released by a later C line only is released (magenta), not lifted and held (review14).
  Session later(runtime::plan(
      ProgramBuilder().directive("stitch", {{"height_mm", "1"}}).A().B("01").C("10").C("01").D(0).E().program(),
      s.profile));
  const std::string shown = later.run("show");
  CHECK_THAT(shown, Catch::Contains("-> .^"));
  CHECK_THAT(shown, !Catch::Contains("-> .!"));
}

TEST_CASE("repl: step, status, show, goto, raw commands, estop and home", "[runtime][repl]") {
  Session s(std::nullopt);
  Session js(small_job(s.profile));
  CHECK_THAT(js.run("status"), Catch::StartsWith("row: 0/6\n"));
  CHECK_THAT(js.run("step 2"), Catch::Contains("row 2/6"));
  CHECK_THAT(js.run("status"), Catch::StartsWith("row: 2/6\n") && Catch::Contains("reed near-heddle"));
  CHECK_THAT(js.run("show"), Catch::Contains(">    3") && Catch::Contains("(woven)"));
  // The in-lay pause before row 4 stops stepping once and shows its message.
  CHECK_THAT(js.run("step 5"), Catch::Contains("lay in the in-lay thread: fibre") && Catch::Contains("row 3/6"));
  CHECK_THAT(js.run("run"), Catch::Contains("row 6/6 (job complete)"));
  CHECK_THAT(js.run("status"), Catch::StartsWith("row: 6/6\n") && Catch::Contains("platform down"));
  CHECK_THAT(js.run("goto 2"), Catch::Contains("before row 2 (row 1/6 woven)"));
  CHECK_THAT(js.run("status"), Catch::StartsWith("row: 1/6\n"));
  CHECK(js.machine.state().beatups == 1);
  CHECK_THAT(js.run("step"), Catch::Contains("row 2/6"));
  CHECK_THAT(js.run("goto 99"), Catch::Contains("ROW must be 1..7"));

  // Raw commands go through the host-side checks.
  CHECK_THAT(s.run("lift 0101"), Catch::Contains("not homed"));
  CHECK_THAT(s.run("home"), Catch::Contains("homed"));
  CHECK_THAT(s.run("shuttle left"), Catch::Contains("already on the left"));
  CHECK_THAT(s.run("lift 01010101"), Catch::Contains("lifted"));
  CHECK_THAT(s.run("release 11111111"), Catch::Contains("released 8 warps by 2 mm"));
  CHECK_THAT(s.run("shuttle right"), Catch::Contains("shuttle now on the right"));
  CHECK(s.machine.state().beatups == 1);
  CHECK_THAT(s.run("lift 0102"), Catch::Contains("string of 0 and 1"));
  CHECK_THAT(s.run("lift 010101010"), Catch::Contains("9 bits"));
  CHECK_THAT(s.run("estop"), Catch::Contains("emergency stop"));
  CHECK_THAT(s.run("lift 01010101"), Catch::Contains("faulted"));
  CHECK_THAT(s.run("home"), Catch::Contains("homed"));
  CHECK_THAT(s.run("step"), Catch::Contains("no job loaded"));
  CHECK_THAT(s.run("frobnicate"), Catch::Contains("unknown command `frobnicate`"));
  CHECK_THAT(s.run("help"), Catch::Contains("goto ROW"));
  CHECK(s.repl.failures() > 0);
  CHECK_FALSE(s.repl.execute("quit"));
}

TEST_CASE("repl: completion words", "[runtime][repl]") {
  const auto& c = runtime::Repl::commands();
  CHECK(std::find(c.begin(), c.end(), "status") != c.end());
  CHECK(runtime::Repl::arguments("shuttle") == std::vector<std::string_view>{"left", "right"});
}

TEST_CASE("repl: scripted through stdin prints `row: 5/N`", "[runtime][repl][cli]") {
  TempDir dir("repl-stdin");
  const auto r = test::run({test::weave_exe(), "repl", test::data_path("acceptance/knit/sample1.wcode"), "--backend", "sim"},
                           dir.path().string(), "step 5\nstatus\nquit\n");
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("row: 5/18\n"));
  CHECK(r.out.find("\033[") == std::string::npos);  // no colours when not a terminal
  const auto bad = test::run({test::weave_exe(), "repl", "--backend", "sim"}, dir.path().string(), "lift 01\nquit\n");
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.err, Catch::Contains("not homed"));
  // An emergency stop is kept by the machine (its state file) across sessions.
  const std::string state = dir.file("s.json");
  auto r2 = test::run({test::weave_exe(), "repl", "--state", state}, dir.path().string(), "home\nestop\n");
  CHECK(r2.exit_code == 0);
  r2 = test::run({test::weave_exe(), "repl", "--state", state}, dir.path().string(), "status\nlift 01\nhome\nlift 01\n");
  CHECK_THAT(r2.out, Catch::Contains("faulted yes (emergency stop)") && Catch::Contains("lifted 01"));
  CHECK_THAT(r2.err, Catch::Contains("faulted"));
}

TEST_CASE("repl: on a real terminal under tmux (line editing, completion, colours)", "[runtime][repl][tmux]") {
  if (!test::Tmux::available()) FAIL("tmux is not installed: run scripts/bootstrap (this terminal test needs it)");
  TempDir dir("repl-tmux");
  test::Tmux t(dir.path().string(), "env HOME=" + dir.path().string() + " TERM=xterm-256color " + test::weave_exe() +
                                        " repl " + test::data_path("acceptance/knit/sample1.wcode") +
                                        " --backend sim --speed 300");
  REQUIRE(t.started());
  CHECK(t.wait_for("weave>"));  // capture-pane trims the prompt's trailing blank
  t.keys("'step 3' Enter");
  CHECK(t.wait_for("row 3/18"));
  t.keys("'sta' Tab Enter");  // Tab completes "sta" to "status"
  CHECK(t.wait_for("row: 3/18"));
  t.keys("'show' Enter");
  CHECK(t.wait_for("legend"));
  CHECK(t.capture().find("\033[") != std::string::npos);  // coloured cells on a terminal
  t.keys("'step 1' Enter");
  CHECK(t.wait_for("row 4/18"));
  t.keys("Up Up Up Enter");  // history: step 3, status, show, step 1 -> "status" again
  CHECK(t.wait_for("row: 4/18"));
  // A run paces in real time (--speed 300: ~0.2 s a row); `pause` typed meanwhile pauses it at a row boundary.
  t.keys("'run' Enter");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  t.keys("'pause' Enter");
  CHECK(t.wait_for("paused before row"));
  CHECK(t.capture().find("(job complete)") == std::string::npos);
  t.keys("'run' Enter");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  t.keys("C-c");  // Ctrl-C pauses too
  CHECK(t.wait_for("paused before row", 2));
  t.keys("'quit' Enter");
  CHECK(t.wait_exit());
}

TEST_CASE("repl: home keeps the thread and time accounting, raw bits must have the job's width",
          "[runtime][repl][polish]") {
  Session js(small_job(Session(std::nullopt).profile));
  CHECK_THAT(js.run("step 2"), Catch::Contains("row 2/6"));
  const hal::MachineState before = js.machine.state();
  REQUIRE(before.beatups == 2);
  CHECK_THAT(js.run("home"), Catch::Contains("homed"));
  const hal::MachineState after = js.machine.state();
  CHECK(after.beatups == before.beatups);
  CHECK(after.weft_mm == before.weft_mm);
  CHECK(after.paid_out_mm == before.paid_out_mm);
  CHECK(after.clock_s > before.clock_s);  // homing took machine time, on top of the job's
  // A 6-warp job on the 8-warp machine: raw bits name exactly its 6 warps.
  Session base(std::nullopt);
  Session narrow(runtime::plan(ProgramBuilder().A().rows(2, 6).E().program(), base.profile));
  CHECK_THAT(narrow.run("step 1"), Catch::Contains("row 1/2"));
  CHECK_THAT(narrow.run("lift 0101"), Catch::Contains("4 bits but the job is 6 warps wide"));
  CHECK_THAT(narrow.run("lift 01010101"), Catch::Contains("8 bits but the job is 6 warps wide"));
  CHECK_THAT(narrow.run("release 11"), Catch::Contains("2 bits but the job is 6 warps wide"));
  CHECK_THAT(narrow.run("lift 010101"), Catch::Contains("lifted 010101"));
}

TEST_CASE("weave run/repl: --speed must be 0 or from 0.001 to 1000000", "[runtime][cli][polish]") {
  TempDir dir("speed");
  for (const char* bad : {"-1", "1e-300", "inf", "nan", "fast", "1e999"}) {
    for (const char* cmd : {"run", "repl"}) {
      const auto r = test::run({test::weave_exe(), cmd, test::data_path("acceptance/knit/sample1.wcode"), "--speed", bad},
                               dir.path().string(), "quit\n");
      INFO(cmd << " --speed " << bad << ": " << r.err);
      CHECK(r.exit_code == 2);
      CHECK_THAT(r.err, Catch::Contains("--speed: must be 0 (as fast as possible) or from 0.001 to 1000000"));
      CHECK(r.err.size() < 400);  // no 300-digit DBL_MAX
    }
  }
}

TEST_CASE("repl: an unknown command in the wrong case or misspelt gets a did-you-mean", "[runtime][repl][polish]") {
  Session s(std::nullopt);
  CHECK_THAT(s.run("STEP"), Catch::Contains("unknown command `STEP`: did you mean `step`?"));
  CHECK_THAT(s.run("stauts"), Catch::Contains("did you mean `status`?"));
  CHECK_THAT(s.run("frobnicate"), !Catch::Contains("did you mean") && Catch::Contains("commands: step"));
}
