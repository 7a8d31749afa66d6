// Tests of the interpreter: motion order, host-side precondition checks, timing, thread accounting, pauses, Ctrl-C.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "job_builder.hpp"
#include "user_error.hpp"
#include "weave/runtime/executor.hpp"
#include "weave/runtime/plan.hpp"
#include "weave/runtime/report.hpp"

using namespace weave;
using weave::test::ProgramBuilder;
using weave::test::RecordingMachine;

namespace {

hal::Profile profile(int warps = 8) {
  hal::Profile p = hal::Profile::prototype();
  p.warps = warps;
  return p;
}

struct ScriptedOperator final : runtime::Operator {
  bool pause_answer = true;
  Decision interrupt_answer = Decision::resume;
  int pauses = 0;
  int interrupts = 0;
  Decision confirm_pause(const runtime::Step&) override {
    ++pauses;
    return pause_answer ? Decision::resume : Decision::stop;
  }
  Decision on_interrupt(const runtime::Step&) override {
    ++interrupts;
    return interrupt_answer;
  }
};

std::string run_error(const wcode::Program& prog, RecordingMachine& m) {
  const auto job = runtime::plan(prog, m.profile());
  runtime::Executor ex(job, m);
  return test::user_error([&] { ex.run(); });
}

}  // namespace

TEST_CASE("executor: each command lowers to the paper's motion sequence, in order", "[runtime][sequence]") {
  RecordingMachine m(profile(4));
  const auto job = runtime::plan(ProgramBuilder().A().B("0101").C("1101").D(0).E().program(), m.profile());
  runtime::Executor ex(job, m);
  REQUIRE(ex.run() == runtime::Executor::Outcome::finished);
  const std::vector<std::string> expected{
      // A: reset and home (the shuttle starts on the left, as the first D0 needs)
      "reset", "home (shuttle on the left)",
      // B: platform down, set solenoids, lift (Sec. 3.1)
      "platform down", "set solenoids 0101", "platform up",
      // C: release the selected warps by one stitch height, together
      "release 3 warps by 2 mm",
      // D: Sec. 3.3 in order
      "reed to near-heddle", "shuttle travels to the right paying out 8 mm weft", "reed to middle", "limiters close",
      "middle blade holds", "clamp lifts", "reed to under-clamp", "clamp presses", "middle blade releases",
      "limiters open", "reed to near-heddle",
      // E: park
      "park"};
  CHECK(m.log == expected);
  CHECK(ex.rows_woven() == 1);
  CHECK(m.state().paid_out_mm == std::vector<double>{2, 2, 0, 2});
}

TEST_CASE("executor: precondition violations stop before moving, naming row and command", "[runtime][preconditions]") {
  SECTION("no A: the machine is not homed") {
    RecordingMachine m(profile(4));
    const auto err = run_error(ProgramBuilder().B("0101").C("1111").D(0).E().program(), m);
    CHECK_THAT(err, Catch::Contains("row 1, line 1, B0101") && Catch::Contains("not homed"));
    CHECK(m.log.empty());
  }
  SECTION("D without this row's B: no shed") {
    RecordingMachine m(profile(4));
    const auto err = run_error(ProgramBuilder().A().B("0101").C("1111").D(0).C("1111").D(1).E().program(), m);
    CHECK_THAT(err, Catch::Contains("row 2, line 6, D1") && Catch::Contains("no shed was formed for this row"));
    // The reed was already near the heddles (0 s); nothing after the refused travel moved.
    CHECK(m.log.back() == "reed to near-heddle");
    CHECK(m.state().travels == 1);
  }
  SECTION("two D in the same direction: the shuttle is on the wrong side") {
    RecordingMachine m(profile(4));
    const auto err = run_error(ProgramBuilder().A().B("0101").C("1111").D(0).B("1010").C("1111").D(0).E().program(), m);
    CHECK_THAT(err, Catch::Contains("row 2, line 7, D0") && Catch::Contains("already on the right"));
  }
  SECTION("a faulted machine (estop) refuses the next command") {
    RecordingMachine m(profile(4));
    const auto job = runtime::plan(ProgramBuilder().A().B("0101").C("1111").D(0).E().program(), m.profile());
    runtime::Executor ex(job, m);
    CHECK(ex.run(0) == runtime::Executor::Outcome::rows_reached);  // A done, at the first safe point
    m.estop();
    try {
      ex.run();
      FAIL("no error");
    } catch (const diag::UserError& e) {
      CHECK_THAT(e.diagnostics().str(), Catch::Contains("row 1, line 2, B0101") && Catch::Contains("faulted"));
    }
  }
  SECTION("a machine that disagrees with the host's model is stopped (emergency stop)") {
    RecordingMachine m(profile(4));
    m.reset();
    m.home(hal::Side::left);
    const auto job = runtime::plan(ProgramBuilder().C("1111").program(), m.profile());
    runtime::Executor ex(job, m);
    m.jacquard().move_platform(hal::Platform::down);  // behind the host's back
    CHECK_THROWS_WITH(ex.run(), Catch::Contains("machine reports platform down (expected up)"));
    CHECK(m.faulted());
  }
}

TEST_CASE("executor: too wide or inconsistent W-code is refused by the plan, before any motion", "[runtime][plan]") {
  const hal::Profile p = profile(8);
  CHECK_THROWS_WITH(runtime::plan(ProgramBuilder().A().B("010101010").C("111111111").D(0).E().program(), p),
                    Catch::Contains("9 warps wide") && Catch::Contains("only 8 warps"));
  CHECK_THROWS_WITH(runtime::plan(ProgramBuilder().A().B("0101").C("111").D(0).E().program(), p),
                    Catch::Contains("3 warp bits") && Catch::Contains("has 4"));
  CHECK_THROWS_WITH(runtime::plan(ProgramBuilder().directive("stitch", {{"width_mm", "3"}}).A().E().program(), p),
                    Catch::Contains("reed pitch of 2 mm"));
  CHECK_THROWS_WITH(runtime::plan(ProgramBuilder().directive("stitch", {{"height_mm", "-1"}}).A().E().program(), p),
                    Catch::Contains("positive number"));
  // A job compiled for a wider machine runs when its own width fits (the other warps are held).
  CHECK_NOTHROW(runtime::plan(ProgramBuilder().directive("machine", {{"warps", "120"}}).A().E().program(), p));
  CHECK_THROWS_WITH(runtime::plan(ProgramBuilder().directive("stitch", {{"height_mm", "4.5"}}).A().E().program(), p),
                    Catch::Contains("@stitch height_mm=4.5 is outside machine") && Catch::Contains("0.5..4 mm"));
}

TEST_CASE("executor: the timing estimate matches Table 2 (138-row hemisphere, about 140 min)", "[runtime][timing]") {
  const hal::Profile p = hal::Profile::prototype();
  const auto job = runtime::plan(ProgramBuilder().A().rows(138, 72).E().program(), p);
  const auto report = nlohmann::json::parse(runtime::dry_run(job, p).report);
  CHECK(report["rows_woven"] == 138);
  const double minutes = report["estimated_minutes"];
  CHECK(minutes == Approx(140).epsilon(0.15));
  CHECK(minutes / 138 == Approx(140.0 / 138).epsilon(0.15));
  // Vest-front (170 rows, 71 warps): 170 min; triple-peak (190 rows, 58 warps): 195 min.
  for (auto [rows, warps, table_min] : {std::tuple{170, 71, 170.0}, std::tuple{190, 58, 195.0}}) {
    const auto r = nlohmann::json::parse(
        runtime::dry_run(runtime::plan(ProgramBuilder().A().rows(rows, warps).E().program(), p), p).report);
    CHECK(r["estimated_minutes"].get<double>() == Approx(table_min).epsilon(0.15));
  }
}

TEST_CASE("executor: warp consumption equals releases x stitch height for every warp", "[runtime][accounting]") {
  const hal::Profile p = profile(12);
  const auto prog = ProgramBuilder().directive("stitch", {{"width_mm", "2"}, {"height_mm", "1.5"}}).A().rows(20, 12).E().program();
  const auto job = runtime::plan(prog, p);
  std::vector<double> expected(12, 0.0);
  for (const auto& st : prog.statements)
    if (const auto* in = std::get_if<wcode::Instruction>(&st); in && in->op == wcode::Op::release)
      for (std::size_t w = 0; w < in->bits.size(); ++w) expected[w] += in->bits[w] * 1.5;
  const auto report = nlohmann::json::parse(runtime::dry_run(job, p).report);
  const auto warp = report["warp_consumption_mm"].get<std::vector<double>>();
  REQUIRE(warp.size() == 12);
  for (std::size_t w = 0; w < 12; ++w) CHECK(warp[w] == Approx(expected[w]));
  CHECK(job.expected_warp_mm == expected);
  CHECK(report["weft_consumption_mm"].get<double>() == Approx(20 * 12 * 2.0));  // full width each row
  CHECK(report["stitch_height_mm"].get<double>() == 1.5);
}

TEST_CASE("executor: @row length_mm sets the row's weft", "[runtime][accounting]") {
  const hal::Profile p = profile(4);
  const auto prog = ProgramBuilder().A().directive("row", {{"index", "1"}, {"length_mm", "5.5"}}).B("0101").C("1111").D(0).E().program();
  const auto report = nlohmann::json::parse(runtime::dry_run(runtime::plan(prog, p), p).report);
  CHECK(report["weft_consumption_mm"].get<double>() == 5.5);
}

TEST_CASE("executor: each row's weft is its own @row length_mm, or the full width where it has none",
          "[runtime][accounting]") {
  const hal::Profile p = profile(4);  // 4 warps of 2 mm: a full-width row lays 8 mm
  const auto prog = ProgramBuilder()
                        .A()
                        .directive("row", {{"index", "1"}, {"length_mm", "5.5"}})
                        .B("0101").C("1111").D(0)
                        .B("1010").C("1111").D(1)  // no @row: full width, not row 1's 5.5 mm
                        .directive("row", {{"index", "3"}, {"length_mm", "3.25"}})
                        .B("0101").C("1111").D(0)
                        .B("1010").C("1111").D(1)
                        .E()
                        .program();
  const auto job = runtime::plan(prog, p);
  std::vector<double> wefts;
  for (const auto& step : job.steps)
    for (const auto& m : step.motions)
      if (m.kind == hal::MotionKind::shuttle) wefts.push_back(m.mm);
  CHECK(wefts == std::vector<double>{5.5, 8.0, 3.25, 8.0});
  CHECK(job.expected_weft_mm == Approx(5.5 + 8.0 + 3.25 + 8.0));
  const auto report = nlohmann::json::parse(runtime::dry_run(job, p).report);
  CHECK(report["weft_consumption_mm"].get<double>() == Approx(24.75));
}

TEST_CASE("executor: @pause and @inlay wait for the operator before the next row", "[runtime][pause]") {
  const hal::Profile p = profile(4);
  const auto prog = ProgramBuilder()
                        .A()
                        .B("0101").C("1111").D(0)
                        .directive("inlay", {{"material", "copper"}})
                        .B("1010").C("1111").D(1)
                        .directive("pause", {{"message", "check tension"}})
                        .E()
                        .program();
  const auto job = runtime::plan(prog, p);
  SECTION("confirmed: the job completes") {
    RecordingMachine m(p);
    ScriptedOperator op;
    runtime::Executor ex(job, m, nullptr, &op);
    CHECK(ex.run() == runtime::Executor::Outcome::finished);
    CHECK(op.pauses == 2);
  }
  SECTION("refused: the job stops before row 2 and parks") {
    RecordingMachine m(p);
    ScriptedOperator op;
    op.pause_answer = false;
    runtime::Executor ex(job, m, nullptr, &op);
    CHECK(ex.run() == runtime::Executor::Outcome::stopped);
    CHECK(ex.rows_woven() == 1);
    CHECK(m.log.back() == "park");
    CHECK_THAT(ex.stop_reason(), Catch::Contains("copper"));
  }
  SECTION("no operator at all: a pause stops the job") {
    RecordingMachine m(p);
    runtime::Executor ex(job, m);
    CHECK(ex.run() == runtime::Executor::Outcome::stopped);
  }
}

TEST_CASE("executor: Ctrl-C pauses at the next row boundary, twice stops and parks", "[runtime][interrupt]") {
  const hal::Profile p = profile(4);
  const auto job = runtime::plan(ProgramBuilder().A().rows(4, 4).E().program(), p);
  std::atomic<int> interrupts{0};
  SECTION("once, operator continues") {
    RecordingMachine m(p);
    ScriptedOperator op;
    runtime::Executor ex(job, m, nullptr, &op);
    ex.interrupts = &interrupts;
    interrupts = 1;
    CHECK(ex.run() == runtime::Executor::Outcome::finished);
    CHECK(op.interrupts == 1);
  }
  SECTION("once, operator pauses: run returns at a safe point with nothing in flight") {
    RecordingMachine m(p);
    ScriptedOperator op;
    op.interrupt_answer = runtime::Operator::Decision::pause;
    runtime::Executor ex(job, m, nullptr, &op);
    ex.interrupts = &interrupts;
    CHECK(ex.run(2) == runtime::Executor::Outcome::rows_reached);
    interrupts = 1;
    CHECK(ex.run() == runtime::Executor::Outcome::paused);
    CHECK(ex.rows_woven() == 2);
    CHECK(ex.run() == runtime::Executor::Outcome::finished);
  }
  SECTION("twice: stop and park without asking") {
    RecordingMachine m(p);
    ScriptedOperator op;
    runtime::Executor ex(job, m, nullptr, &op);
    ex.interrupts = &interrupts;
    CHECK(ex.run(1) == runtime::Executor::Outcome::rows_reached);
    interrupts = 2;
    CHECK(ex.run() == runtime::Executor::Outcome::stopped);
    CHECK(op.interrupts == 0);
    CHECK(m.log.back() == "park");
    CHECK(ex.rows_woven() == 1);
  }
}

TEST_CASE("executor: a machine fault during a motion stops the job with its row and command", "[runtime][fault]") {
  RecordingMachine m(profile(4));
  m.fault_at = 2 + 3 + 1 + 1;  // A (2), B (3), C (1), reed (1): the shuttle travel of row 1
  const auto job = runtime::plan(ProgramBuilder().A().rows(2, 4).E().program(), m.profile());
  runtime::Executor ex(job, m);
  CHECK_THROWS_WITH(ex.run(), Catch::Contains("row 1, line 4, D0") &&
                                  Catch::Contains("machine fault during `shuttle travels") &&
                                  Catch::Contains("emergency stop"));
  CHECK(m.faulted());
  CHECK(m.state().travels == 0);
  // The backend refuses further motion until reset; the host refuses before asking it.
  CHECK_THROWS_WITH(ex.run(), Catch::Contains("faulted"));
  CHECK(m.log.size() == 8);  // the 7 done and the faulted travel; nothing was asked of the machine after
}

TEST_CASE("executor: each C line of a row releases one stitch height, paid out and timed (mrel11)", "[runtime][accounting][releases]") {
  const hal::Profile p = profile(3);
  // Row 1 releases warp 2 three stitch heights, warps 1 and 3 two; row 2 one each (s_h 1.2 mm).
  const auto prog = ProgramBuilder()
                        .directive("stitch", {{"width_mm", "2"}, {"height_mm", "1.2"}})
                        .A().B("010").C("111").C("111").C("010").D(0)
                        .B("101").C("111").D(1)
                        .E()
                        .program();
  const auto job = runtime::plan(prog, p);
  CHECK(job.rows == 2);
  REQUIRE(job.expected_warp_mm.size() == 3);
  CHECK(job.expected_warp_mm[0] == Approx(3.6));
  CHECK(job.expected_warp_mm[1] == Approx(4.8));
  CHECK(job.expected_warp_mm[2] == Approx(3.6));
  RecordingMachine m(p);
  runtime::Executor ex(job, m);
  REQUIRE(ex.run() == runtime::Executor::Outcome::finished);
  CHECK(m.state().paid_out_mm[0] == Approx(3.6));
  CHECK(m.state().paid_out_mm[1] == Approx(4.8));
  CHECK(m.state().paid_out_mm[2] == Approx(3.6));
  // The time: every C line's beam time, as the compiler's estimate counts it.
  const runtime::DryRun d = runtime::dry_run(job, p);
  const double estimate = p.estimate_s({hal::Profile::Row{true, 3}, hal::Profile::Row{true, 1}}, 0, 1.2);
  CHECK(d.estimated_minutes * 60 == Approx(estimate).margin(1e-6));
  CHECK(d.estimated_minutes * 60 > p.estimate_s({hal::Profile::Row{true, 1}, hal::Profile::Row{true, 1}}, 0, 1.2) + 1);
  // The beams' limit: C lines x s_h within the profile's stitch height maximum (4 mm here).
  const auto over = ProgramBuilder()
                        .directive("stitch", {{"width_mm", "2"}, {"height_mm", "1.2"}})
                        .A().B("010").C("111").C("111").C("111").C("111").D(0).E()
                        .program();
  CHECK_THROWS_WITH(runtime::plan(over, p),
                    Catch::Contains("row 1's C line 4 releases 4 x 1.2 mm = 4.8 mm a row, beyond machine `prototype`'s "
                                    "stitch height maximum 4 mm") &&
                        Catch::Contains("at most 3 C lines"));
  CHECK_NOTHROW(runtime::plan(ProgramBuilder().directive("stitch", {{"height_mm", "2"}}).A().B("01").C("11").C("11").D(0).E().program(), p));
}
