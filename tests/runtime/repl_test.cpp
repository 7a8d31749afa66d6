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
}

TEST_CASE("repl: on a real terminal under tmux (line editing, completion, colours)", "[runtime][repl][tmux]") {
  if (std::system("command -v tmux >/dev/null 2>&1") != 0) {
    WARN("tmux is not installed: skipping the terminal test of the REPL");
    return;
  }
  TempDir dir("repl-tmux");
  const std::string sock = dir.file("tmux.sock");
  const std::string tmux = "tmux -S " + sock + " -f /dev/null";
  auto sh = [](const std::string& cmd) { return std::system(cmd.c_str()); };
  const std::string cmd = "env HOME=" + dir.path().string() + " TERM=xterm-256color " + test::weave_exe() + " repl " +
                          test::data_path("acceptance/knit/sample1.wcode") + " --backend sim";
  REQUIRE(sh(tmux + " new-session -d -s weave -x 160 -y 50 '" + cmd + "'") == 0);
  auto capture = [&] {
    const std::string file = dir.file("pane.txt");
    sh(tmux + " capture-pane -p -e -t weave > " + file);
    std::string t;
    hal::read_file_if_exists(file, t);
    return t;
  };
  auto wait_for = [&](const std::string& needle) {
    for (int i = 0; i < 100; ++i) {
      if (capture().find(needle) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  CHECK(wait_for("weave>"));  // capture-pane trims the trailing blank
  // "sta" + Tab completes to "status"; the line is edited with the libedit prompt.
  sh(tmux + " send-keys -t weave 'step 3' Enter");
  CHECK(wait_for("row 3/18"));
  sh(tmux + " send-keys -t weave 'sta' Tab Enter");
  CHECK(wait_for("row: 3/18"));
  sh(tmux + " send-keys -t weave 'show' Enter");
  CHECK(wait_for("legend"));
  CHECK(capture().find("\033[") != std::string::npos);  // coloured cells on a terminal
  // History: Up recalls "show"; Ctrl-A/Ctrl-K edit the line.
  sh(tmux + " send-keys -t weave 'step 1' Enter");
  CHECK(wait_for("row 4/18"));
  sh(tmux + " send-keys -t weave Up Up Up Enter");  // -> "status" again (history: step 3, status, show, step 1)
  CHECK(wait_for("row: 4/18"));
  sh(tmux + " send-keys -t weave 'quit' Enter");
  for (int i = 0; i < 100 && sh(tmux + " has-session -t weave 2>/dev/null") == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK(sh(tmux + " has-session -t weave 2>/dev/null") != 0);  // the REPL left on `quit`
  sh(tmux + " kill-server 2>/dev/null");
}
