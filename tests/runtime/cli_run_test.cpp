// End-to-end tests of `weave run` and `weave check`: examples, report, refusals before motion, journal, kill -9 and resume.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "data_path.hpp"
#include "process.hpp"
#include "temp_dir.hpp"
#include "tmux.hpp"
#include "weave/wcode/wcode_reader.hpp"
#include "slurp.hpp"

using namespace weave;
using weave::test::TempDir;

namespace {

const std::vector<std::string> kExamples{"sample1", "sample2", "sample3"};

std::string example(const std::string& name) { return test::data_path("acceptance/knit/" + name + ".wcode"); }

using weave::test::slurp;

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

/// The report without the fields that describe how the run went (not what the machine did).
nlohmann::json essentials(nlohmann::json j) {
  j.erase("resumed");
  return j;
}

}  // namespace

TEST_CASE("weave run: every example runs on the simulator within 15% of Table 2 with exact warp accounting",
          "[runtime][cli]") {
  for (const auto& name : kExamples) {
    TempDir dir("example");
    const std::string report = dir.file("r.json");
    const auto r = test::run({test::weave_exe(), "run", example(name), "--backend", "sim", "--report", report, "-q"},
                             dir.path().string());
    INFO(name << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const auto j = read_json(report);
    const auto program = wcode::load_wcode(example(name));
    int rows = 0;
    std::vector<double> expected;
    for (const auto& st : program.statements) {
      const auto* in = std::get_if<wcode::Instruction>(&st);
      if (!in) continue;
      if (in->op == wcode::Op::shuttle) ++rows;
      if (in->op == wcode::Op::release) {
        expected.resize(in->bits.size(), 0.0);
        for (std::size_t w = 0; w < in->bits.size(); ++w) expected[w] += in->bits[w] * 2.0;  // s_h = 2 mm
      }
    }
    CHECK(j["completed"] == true);
    CHECK(j["rows_woven"] == rows);
    // Table 2: 140 min for 138 rows (hemisphere), i.e. 60.9 s per row.
    const double minutes_per_row = j["estimated_minutes"].get<double>() / rows;
    CHECK(minutes_per_row == Approx(140.0 / 138.0).epsilon(0.15));
    CHECK(j["warp_consumption_mm"].get<std::vector<double>>() == expected);
    CHECK(j["weft_consumption_mm"].get<double>() == Approx(rows * expected.size() * 2.0));
  }
}

TEST_CASE("weave check: validates, then dry-runs on the simulator", "[runtime][cli]") {
  TempDir dir("check");
  const auto r = test::run({test::weave_exe(), "check", example("sample1")}, dir.path().string());
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("dry run: 18 rows") && Catch::Contains("min"));
}

TEST_CASE("weave run: malformed or too-wide W-code is refused before any motion with exit 1", "[runtime][cli]") {
  TempDir dir("refuse");
  const std::string state = dir.file("state.json");
  const std::string journal = dir.file("j.journal");
  auto refused = [&](const std::string& text, const std::string& expect) {
    const std::string file = dir.file("bad.wcode");
    diag::write_file_atomic(file, text);
    const auto r = test::run({test::weave_exe(), "run", file, "--backend", "sim", "--state", state, "--journal",
                              journal, "-q"},
                             dir.path().string());
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains(expect));
    CHECK_FALSE(std::filesystem::exists(state));    // the machine never moved (nothing to persist)
    CHECK_FALSE(std::filesystem::exists(journal));  // no command began
  };
  refused("A\nB01x1\nC1111\nD0\nE\n", "bad.wcode:2");
  refused("A\nB0101\nC1111\nD0\n", "E");
  refused("B0101\nC1111\nD0\nE\n", "A");
  std::string wide = "A\nB";
  for (int i = 0; i < 101; ++i) wide.push_back(i % 2 ? '1' : '0');
  wide += "\nC" + std::string(101, '1') + "\nD0\nE\n";
  refused(wide, "101");
  // A row's C lines beyond the beams' limit (mrel11): 3 x 2 mm over the header's 5 mm (the reader),
  // 3 x 2 mm over the prototype's 4 mm (the plan, on the machine it runs on), a 9th C line.
  refused("@machine warps=4 height_max_mm=5\n@stitch width_mm=2 height_mm=2\nA\nB0101\nC1111\nC1111\nC0101\nD0\nE\n",
          "bad.wcode:7:1: error: 3 C lines in the row that starts at line 4");
  refused("@stitch width_mm=2 height_mm=2\nA\nB0101\nC1111\nC1111\nC0101\nD0\nE\n",
          "bad.wcode:6:1: error: row 1's C line 3 releases 3 x 2 mm = 6 mm a row");
  refused("A\nB0101\n" + [] { std::string c; for (int k = 0; k < 9; ++k) c += "C0101\n"; return c; }() + "D0\nE\n",
          "bad.wcode:11:1: error: a 9th C in the row");
  // weave check judges it against the prototype's too, exit 1, in the W-code check's words with a note
  // naming what it used (tidy12); two C lines within the limit check and dry-run.
  {
    const std::string file = dir.file("c.wcode");
    diag::write_file_atomic(file, "@stitch width_mm=2 height_mm=2\nA\nB0101\nC1111\nC1111\nC0101\nD0\nE\n");
    const auto c = test::run({test::weave_exe(), "check", file}, dir.path().string());
    CHECK(c.exit_code == 1);
    CHECK_THAT(c.err, Catch::Contains("c.wcode:5:1: note: the row that starts at line 3 repeats C") &&
                          Catch::Contains("c.wcode:6:1: error:") &&
                          Catch::Contains("beyond the machine's height_max_mm=4 (the prototype's default"));
    diag::write_file_atomic(file, "@stitch width_mm=2 height_mm=2\nA\nB0101\nC1111\nC0101\nD0\nE\n");
    const auto ok = test::run({test::weave_exe(), "check", file}, dir.path().string());
    INFO(ok.err);
    CHECK(ok.exit_code == 0);
    CHECK_THAT(ok.out, Catch::Contains("warp 2..4 mm per thread"));
  }
  const auto r = test::run({test::weave_exe(), "run", dir.file("missing.wcode")}, dir.path().string());
  CHECK(r.exit_code == 1);
}

TEST_CASE("weave run: backends are chosen by name, mcu and gpio need --device", "[runtime][cli]") {
  TempDir dir("backend");
  for (const std::string b : {"mcu", "gpio"}) {
    const auto r = test::run({test::weave_exe(), "run", example("sample1"), "--backend", b}, dir.path().string());
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains("needs --device"));
  }
  const auto r = test::run({test::weave_exe(), "run", example("sample1"), "--backend", "tcp"}, dir.path().string());
  CHECK(r.exit_code == 2);  // a usage error, refused before anything is read
  CHECK_THAT(r.err, Catch::Contains("unknown backend"));
}

TEST_CASE("weave run: pauses need the operator, --yes continues and logs it, --log timestamps every command",
          "[runtime][cli]") {
  TempDir dir("pause");
  std::string text = slurp(example("sample1"));
  const auto at = text.find("D0\n") + 3;
  text.insert(at, "@pause message=\"check the weft tension\"\n");
  const std::string file = dir.file("paused.wcode");
  diag::write_file_atomic(file, text);
  const std::string log = dir.file("run.log");
  auto r = test::run({test::weave_exe(), "run", file, "-q"}, dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("needs the operator") && Catch::Contains("--yes"));
  r = test::run({test::weave_exe(), "run", file, "--yes", "--log", log, "-q"}, dir.path().string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  const std::string l = slurp(log);
  CHECK_THAT(l, Catch::Contains("auto-continued (--yes)") && Catch::Contains("check the weft tension"));
  int begins = 0;
  int dones = 0;
  std::istringstream in(l);
  for (std::string line; std::getline(in, line);) {
    CHECK(line.size() > 24);
    CHECK(line[4] == '-');
    CHECK(line[23] == 'Z');  // 2026-12-12T08:01:02.345Z
    begins += line.find(" begin ") != std::string::npos;
    dones += line.find(" done ") != std::string::npos;
  }
  CHECK(begins == 2 + 18 * 3);
  CHECK(dones == 2 + 18 * 3);
}

TEST_CASE("weave run: a journal for another W-code file, or a corrupt one, is refused", "[runtime][cli][journal]") {
  TempDir dir("foreign");
  const std::string state = dir.file("s.json");
  const std::string journal = dir.file("j.journal");
  auto r = test::run({test::weave_exe(), "run", example("sample1"), "--state", state, "--journal", journal, "-q"},
                     dir.path().string());
  REQUIRE(r.exit_code == 0);
  r = test::run({test::weave_exe(), "run", example("sample2"), "--state", state, "--journal", journal, "--resume", "-q"},
                dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("another W-code file"));
  r = test::run({test::weave_exe(), "run", example("sample1"), "--state", state, "--journal", journal, "-q"},
                dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("already exists"));
  std::string text = slurp(journal);
  text[text.find("done 5") + 5] = '9';
  diag::write_file_atomic(journal, text);
  r = test::run({test::weave_exe(), "run", example("sample1"), "--state", state, "--journal", journal, "--resume", "-q"},
                dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("corrupt"));
  r = test::run({test::weave_exe(), "run", example("sample1"), "--resume"}, dir.path().string());
  CHECK(r.exit_code == 2);
}

TEST_CASE("weave run: SIGKILL at random moments, then --resume, ends exactly like an uninterrupted run",
          "[runtime][cli][kill]") {
  const std::string job = example("sample3");  // 32 rows, several hundred motions
  const std::string speed = "40000";           // ~50 ms of wall time per run on a quick machine
  TempDir ref_dir("kill-ref");
  const auto ref = test::run({test::weave_exe(), "run", job, "--state", ref_dir.file("s.json"), "--journal",
                              ref_dir.file("j"), "--report", ref_dir.file("r.json"), "--speed", speed, "-q"},
                             ref_dir.path().string());
  REQUIRE(ref.exit_code == 0);
  const std::string ref_state = slurp(ref_dir.file("s.json"));
  const auto ref_report = essentials(read_json(ref_dir.file("r.json")));

  // Each trial kills three sessions, then lets the fourth finish. The verdict holds at any
  // machine speed: the first kill is asynchronous but only once the run has begun writing its
  // journal (or it has finished, which is allowed); the second and third are at points the
  // program reaches (WEAVE_TEST_KILL, docs/testing.md): after a motion is committed, and after a
  // motion was performed but before its commit, which always leaves a command in flight.
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> delay_us(0, 20000);
  std::uniform_int_distribution<int> motion(1, 80);
  int kills = 0;
  int hook_kills = 0;
  int resumed_in_flight = 0;
  for (int trial = 0; trial < 30; ++trial) {
    TempDir dir("kill");
    const std::string state = dir.file("s.json");
    const std::string journal = dir.file("j");
    const std::string report = dir.file("r.json");
    bool started = false;
    int code = -1;
    bool last_killed_in_flight = false;
    for (int attempt = 0; attempt < 4; ++attempt) {
      std::vector<std::string> args{test::weave_exe(), "run",    job,   "--state", state,   "--journal",
                                    journal,           "--report", report, "--speed", speed, "-q"};
      if (started) args.push_back("--resume");
      std::vector<std::string> env;
      if (attempt == 1) env.push_back("WEAVE_TEST_KILL=commit:" + std::to_string(motion(rng)));
      if (attempt == 2) env.push_back("WEAVE_TEST_KILL=perform:" + std::to_string(motion(rng)));
      const pid_t pid = test::spawn(args, dir.file("out.txt"), dir.file("err.txt"), "", env);
      if (attempt == 0) {
        // Bounded by the run itself: it either writes its journal or exits.
        while (!std::filesystem::exists(journal) && !test::has_exited(pid))
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
        ::kill(pid, SIGKILL);
      }
      code = test::wait_exit(pid);
      if (code == -SIGKILL) {
        ++kills;
        if (attempt > 0) ++hook_kills;
      }
      last_killed_in_flight = attempt == 2 && code == -SIGKILL;
      started = std::filesystem::exists(journal);
      if (code == 0) break;
      INFO("trial " << trial << " attempt " << attempt << ": " << slurp(dir.file("err.txt")));
      REQUIRE(code == -SIGKILL);
    }
    INFO("trial " << trial << ": " << slurp(dir.file("err.txt")));
    REQUIRE(code == 0);
    CHECK(slurp(state) == ref_state);
    const auto rep = read_json(report);
    CHECK(essentials(rep) == ref_report);
    const bool in_flight = !rep["resumed"].is_null() && !rep["resumed"]["in_flight"].is_null();
    if (in_flight) ++resumed_in_flight;
    // A kill between a performed motion and its commit always leaves that command in flight.
    if (last_killed_in_flight) CHECK(in_flight);
  }
  CHECK(hook_kills == 60);  // every hooked kill point lies within the job (80 < its motions / 3)
  CHECK(kills >= 60);
  CHECK(resumed_in_flight == 30);
}

TEST_CASE("weave run: Ctrl-C without a terminal stops at a row boundary and parks, --resume finishes the job",
          "[runtime][cli][interrupt]") {
  TempDir dir("sigint");
  const std::string job = example("sample3");
  std::vector<std::string> args{test::weave_exe(), "run",      job,   "--state", dir.file("s.json"), "--journal",
                                dir.file("j"),     "--report", dir.file("r.json"), "--speed", "4000", "-q",
                                "--log",           dir.file("log")};
  const pid_t pid = test::spawn(args, dir.file("out.txt"), dir.file("err.txt"));
  // Press Ctrl-C once row 1 is done (statement 3 is its D), whatever the machine's load.
  for (int i = 0; i < 1000 && slurp(dir.file("j")).find("done 3|") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGINT);
  const int code = test::wait_exit(pid);
  INFO(slurp(dir.file("err.txt")));
  REQUIRE(code == 1);
  CHECK_THAT(slurp(dir.file("err.txt")), Catch::Contains("stopped by the operator before row") &&
                                             Catch::Contains("--resume"));
  auto rep = read_json(dir.file("r.json"));
  CHECK(rep["completed"] == false);
  const int woven = rep["rows_woven"];
  CHECK(woven > 0);
  CHECK(woven < 32);
  const auto state = nlohmann::json::parse(slurp(dir.file("s.json")));
  CHECK(state["platform"] == "down");  // parked
  CHECK(state["beatups"] == woven);
  args.push_back("--resume");
  const auto r = test::run(args, dir.path().string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  rep = read_json(dir.file("r.json"));
  CHECK(rep["completed"] == true);
  CHECK(rep["rows_woven"] == 32);
  CHECK(rep["resumed"]["rows_already_woven"] == woven);
  CHECK_THAT(slurp(dir.file("log")), Catch::Contains("stopped by the operator"));
}

TEST_CASE("weave run: on a terminal the progress bar shows row, percentage, elapsed time and ETA",
          "[runtime][cli][tmux]") {
  if (!test::Tmux::available()) FAIL("tmux is not installed: run scripts/bootstrap (this terminal test needs it)");
  TempDir dir("progress-tmux");
  test::Tmux t(dir.path().string(), test::weave_exe() + " run " + example("sample1") +
                                        " --speed 1000; echo exit=$?; sleep 30");
  REQUIRE(t.started());
  CHECK(t.wait_for("ETA"));
  const std::string pane = t.capture();
  CHECK_THAT(pane, Catch::Contains("row ") && Catch::Contains("/18 [#") && Catch::Contains("%") &&
                       Catch::Contains("elapsed 0:00:0"));
  CHECK(t.wait_for("exit=0"));
  CHECK_THAT(t.capture(), Catch::Contains("row 18/18 [########################] 100.0%"));
}

namespace {

/// A small W-code text of `warps` warps and two rows, with `header` lines before A.
std::string wide_wcode(int warps, const std::string& header) {
  std::string t = header + "A\n";
  for (int r = 0; r < 2; ++r) {
    t += "B";
    for (int i = 0; i < warps; ++i) t.push_back((i + r) % 2 ? '1' : '0');
    t += "\nC" + std::string(static_cast<std::size_t>(warps), '1') + "\nD" + std::to_string(r % 2) + "\n";
  }
  return t + "E\n";
}

}  // namespace

TEST_CASE("weave run: the file's @machine warps=N sets the simulated machine's width, --machine-warps overrides",
          "[runtime][cli][machine]") {
  TempDir dir("machine");
  const std::string wide = dir.file("wide.wcode");
  diag::write_file_atomic(wide, wide_wcode(144, "@machine warps=200\n"));
  auto r = test::run({test::weave_exe(), "run", wide, "--report", dir.file("r.json"), "-q"}, dir.path().string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  if (r.exit_code == 0) CHECK(read_json(dir.file("r.json"))["warps"] == 144);
  // Overriding with a narrower machine refuses, naming the option.
  r = test::run({test::weave_exe(), "run", wide, "--machine-warps", "120", "-q"}, dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("144") && Catch::Contains("--machine-warps"));
  // No @machine: the prototype's 100; the message says how to fix it, and the fix works.
  const std::string w101 = dir.file("w101.wcode");
  diag::write_file_atomic(w101, wide_wcode(101, ""));
  r = test::run({test::weave_exe(), "run", w101, "-q"}, dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("prototype") && Catch::Contains("--machine-warps N"));
  r = test::run({test::weave_exe(), "run", w101, "--machine-warps", "101", "-q"}, dir.path().string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  // The REPL too.
  r = test::run({test::weave_exe(), "repl", wide}, dir.path().string(), "step 2\nstatus\nquit\n");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("row: 2/2") && Catch::Contains("200 warps"));
  r = test::run({test::weave_exe(), "repl", w101, "--machine-warps", "101"}, dir.path().string(), "step 1\nquit\n");
  CHECK(r.exit_code == 0);
}

TEST_CASE("weave run: --resume refuses a file that is not a journal of this W-code and leaves it untouched",
          "[runtime][cli][journal]") {
  TempDir dir("notjournal");
  const std::string journal = dir.file("J");
  const std::string state = dir.file("S");
  auto resume = [&] {
    return test::run({test::weave_exe(), "run", example("sample1"), "-q", "--journal", journal, "--state", state,
                      "--resume"},
                     dir.path().string());
  };
  for (const std::string& junk : {std::string("not a journal"), std::string(),
                                  std::string("\x8f\x01\xfe\x7f random bytes \x02\x03", 20),
                                  std::string("weave-journal 1 sha256=0000")}) {
    diag::write_file_atomic(journal, junk);
    std::filesystem::remove(state);
    const auto r = resume();
    INFO("journal content `" << junk << "`: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Catch::Contains(journal));
    CHECK(slurp(journal) == junk);  // never overwritten
    CHECK_FALSE(std::filesystem::exists(state));
  }
  // A missing journal with --resume is an error too.
  std::filesystem::remove(journal);
  auto r = resume();
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("nothing to resume"));
  CHECK_FALSE(std::filesystem::exists(journal));
  // An empty journal is reused by a fresh start.
  diag::write_file_atomic(journal, "");
  r = test::run({test::weave_exe(), "run", example("sample1"), "-q", "--journal", journal, "--state", state},
                dir.path().string());
  CHECK(r.exit_code == 0);
  CHECK(resume().exit_code == 0);  // a finished job resumes to "done"
}

TEST_CASE("weave run: a second run on the same journal or state file is refused while the first runs",
          "[runtime][cli][lock]") {
  TempDir dir("lock");
  const std::string journal = dir.file("J");
  const std::string state = dir.file("S");
  const pid_t pid = test::spawn({test::weave_exe(), "run", example("sample3"), "-q", "--journal", journal, "--state",
                                 state, "--speed", "200"},
                                dir.file("out.txt"), dir.file("err.txt"));
  for (int i = 0; i < 1000 && slurp(journal).find("begin") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::string in_use = "in use by another weave process (pid " + std::to_string(pid) + ")";
  auto r = test::run({test::weave_exe(), "run", example("sample3"), "-q", "--journal", journal, "--state",
                      dir.file("S2"), "--resume"},
                     dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("journal " + journal) && Catch::Contains(in_use));
  r = test::run({test::weave_exe(), "run", example("sample3"), "-q", "--journal", dir.file("J2"), "--state", state},
                dir.path().string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("state file " + state) && Catch::Contains(in_use));
  CHECK_FALSE(std::filesystem::exists(dir.file("J2")));
  r = test::run({test::weave_exe(), "repl", "--state", state}, dir.path().string(), "status\nquit\n");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains(in_use));
  ::kill(pid, SIGKILL);
  CHECK(test::wait_exit(pid) == -SIGKILL);
  // Once the holder is gone the lock is free again: the job resumes and finishes.
  r = test::run({test::weave_exe(), "run", example("sample3"), "-q", "--journal", journal, "--state", state,
                 "--resume"},
                dir.path().string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
}

TEST_CASE("weave run: a stop (Ctrl-C twice, or at a pause) then --resume reports the uninterrupted job time",
          "[runtime][cli][interrupt][interruption]") {
  TempDir dir("interruption");
  // An in-lay pause between rows 2 and 3.
  std::string text = wide_wcode(8, "");
  text.insert(text.find("\n", text.find("D1")) + 1, "@inlay material=fibre\nB01010101\nC11111111\nD0\nB10101010\nC11111111\nD1\n");
  const std::string file = dir.file("inlay.wcode");
  diag::write_file_atomic(file, text);
  auto run = [&](const std::string& tag, std::vector<std::string> extra) {
    std::vector<std::string> args{test::weave_exe(), "run", file, "-q", "--state", dir.file(tag + ".s"),
                                  "--journal", dir.file(tag + ".j"), "--report", dir.file(tag + ".r")};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run(args, dir.path().string());
  };
  auto r = run("ref", {"-y"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto ref = read_json(dir.file("ref.r"));
  CHECK(ref["interruption_seconds"] == 0.0);
  // Without a terminal and without --yes the job stops (and parks) at the pause.
  r = run("p", {});
  REQUIRE(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("pause"));
  r = run("p", {"--resume", "-y"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto got = read_json(dir.file("p.r"));
  CHECK(got["completed"] == true);
  CHECK(got["machine_seconds"] == ref["machine_seconds"]);
  CHECK(got["interruption_seconds"].get<double>() > 0);
  auto same = [](nlohmann::json j) {
    j.erase("resumed");
    j.erase("interruption_seconds");
    return j;
  };
  CHECK(same(got) == same(ref));
  // The machine's own clock did spend the interruption.
  const auto st = read_json(dir.file("p.s"));
  CHECK(st["clock_s"].get<double>() ==
        Approx(ref["machine_seconds"].get<double>() + got["interruption_seconds"].get<double>()));
}

TEST_CASE("weave run: Ctrl-C twice then --resume ends with the uninterrupted run's machine time",
          "[runtime][cli][interrupt][interruption]") {
  TempDir dir("sigint-time");
  const std::string job = example("sample3");
  auto r = test::run({test::weave_exe(), "run", job, "-q", "--report", dir.file("ref.r")}, dir.path().string());
  REQUIRE(r.exit_code == 0);
  const auto ref = read_json(dir.file("ref.r"));
  std::vector<std::string> args{test::weave_exe(), "run", job, "--state", dir.file("s.json"), "--journal",
                                dir.file("j"), "--report", dir.file("r.json"), "--speed", "4000", "-q"};
  const pid_t pid = test::spawn(args, dir.file("out.txt"), dir.file("err.txt"));
  for (int i = 0; i < 1000 && slurp(dir.file("j")).find("done 3|") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGINT);
  REQUIRE(test::wait_exit(pid) == 1);
  args.push_back("--resume");
  r = test::run(args, dir.path().string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto got = read_json(dir.file("r.json"));
  CHECK(got["machine_seconds"] == ref["machine_seconds"]);
  CHECK(got["estimated_minutes"] == ref["estimated_minutes"]);
  CHECK(got["warp_consumption_mm"] == ref["warp_consumption_mm"]);
  CHECK(got["interruption_seconds"].get<double>() > 0);
}
