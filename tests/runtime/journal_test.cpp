// Tests of the journal format and of resuming after a crash at every motion (in process).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "job_builder.hpp"
#include "temp_dir.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/runtime/digest.hpp"
#include "weave/runtime/executor.hpp"
#include "weave/runtime/journal.hpp"
#include "weave/runtime/report.hpp"

using namespace weave;
using weave::test::ProgramBuilder;
using weave::test::RecordingMachine;
using weave::test::TempDir;

namespace {

void append_raw(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::app | std::ios::binary) << bytes;
}

std::string slurp(const std::string& path) {
  std::string t;
  REQUIRE(diag::read_file_if_exists(path, t));
  return t;
}

}  // namespace

TEST_CASE("digest: SHA-256 and CRC-32 known answers", "[runtime][journal]") {
  CHECK(runtime::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(runtime::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(runtime::sha256_hex(std::string(1000, 'a')) ==
        "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
  CHECK(runtime::crc32("123456789") == 0xCBF43926u);
}

TEST_CASE("journal: records round-trip, torn tail tolerated, corruption and foreign files refused", "[runtime][journal]") {
  TempDir dir("journal");
  const std::string path = dir.file("job.journal");
  {
    auto j = runtime::Journal::create(path, "abc", 5);
    j.start();
    j.begin(0);
    j.done(0);
    j.ack(1);
    j.begin(2);
  }
  auto c = runtime::Journal::read(path, "abc");
  CHECK(c.steps == 5);
  CHECK(c.starts == 1);
  CHECK(c.done == std::set<std::size_t>{0, 1});
  CHECK(c.in_flight == std::size_t{2});
  CHECK_FALSE(c.torn_tail);

  CHECK_THROWS_WITH(runtime::Journal::create(path, "abc", 5), Catch::Contains("--resume"));
  CHECK_THROWS_WITH(runtime::Journal::read(path, "other"), Catch::Contains("another W-code file"));
  CHECK_THROWS_WITH(runtime::Journal::read(dir.file("missing"), "abc"), Catch::Contains("nothing to resume"));

  SECTION("a torn last record (cut mid-line) is dropped and cut away on reopen") {
    const auto before = slurp(path);
    append_raw(path, runtime::Journal::record("done 2").substr(0, 5));
    auto t = runtime::Journal::read(path, "abc");
    CHECK(t.torn_tail);
    CHECK(t.in_flight == std::size_t{2});
    {
      auto j = runtime::Journal::reopen(path, t, "abc", 5);
      j.done(2);
    }
    CHECK(slurp(path) == before + runtime::Journal::record("done 2"));
    CHECK(runtime::Journal::read(path, "abc").done.count(2));
  }
  SECTION("a last line with a bad checksum is torn too") {
    append_raw(path, "done 2|crc32=00000000\n");
    CHECK(runtime::Journal::read(path, "abc").torn_tail);
  }
  SECTION("a corrupt record in the middle is refused") {
    std::string text = slurp(path);
    const auto at = text.find("done 0");
    text[at + 5] = '7';  // "done 7": checksum no longer matches
    diag::write_file_atomic(path, text);
    CHECK_THROWS_WITH(runtime::Journal::read(path, "abc"), Catch::Contains("corrupt at record 4"));
  }
  SECTION("a record changed into another valid record is refused by its checksum alone") {
    std::string text = slurp(path);
    const auto at = text.find("ack 1|");
    text[at + 4] = '3';  // "ack 3": consistent with the others, only the CRC tells
    diag::write_file_atomic(path, text);
    CHECK_THROWS_WITH(runtime::Journal::read(path, "abc"), Catch::Contains("corrupt at record 5"));
  }
  SECTION("records that contradict each other are refused") {
    append_raw(path, runtime::Journal::record("begin 3"));
    append_raw(path, runtime::Journal::record("done 3"));
    CHECK_THROWS_WITH(runtime::Journal::read(path, "abc"), Catch::Contains("while 2 is in flight"));
  }
}

TEST_CASE("journal: every contradiction between records is refused, naming the record", "[runtime][journal]") {
  TempDir dir("journal-contradictions");
  const std::string path = dir.file("job.journal");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"begin 0", "done 0", "begin 0"}, "corrupt at record 5: begin 0 after it was done"},
      {{"ack 1", "begin 1"}, "corrupt at record 4: begin 1 after it was done"},
      {{"begin 0", "begin 1"}, "corrupt at record 4: begin 1 while 0 is in flight"},
      {{"done 0"}, "corrupt at record 3: done 0 without its begin"},
      {{"begin 0", "done 1"}, "corrupt at record 4: done 1 without its begin"},
      {{"begin 0", "ack 1"}, "corrupt at record 4: ack 1 while 0 is in flight"},
      {{"begin 0", "interruption 5"}, "corrupt at record 4: interruption while 0 is in flight"},
      {{"launch 0"}, "corrupt at record 3: unknown record"},
      {{"begin x"}, "corrupt at record 3: unknown record"},
  };
  for (const auto& [records, expect] : cases) {
    INFO(expect);
    std::filesystem::remove(path);
    { runtime::Journal::create(path, "abc", 5).start(); }
    for (const auto& r : records) append_raw(path, runtime::Journal::record(r));
    append_raw(path, runtime::Journal::record("start"));  // so that the last bad record is not a torn tail
    CHECK_THROWS_WITH(runtime::Journal::read(path, "abc"), Catch::Contains(expect));
  }
}

TEST_CASE("resume: a crash before any motion, or between any motion and its commit, resumes to the uninterrupted state",
          "[runtime][resume]") {
  const hal::Profile p = [] {
    hal::Profile x = hal::Profile::prototype();
    x.warps = 6;
    return x;
  }();
  const auto prog = ProgramBuilder().A().rows(3, 6).directive("pause", {{"message", "m"}}).E().program();
  const auto job = runtime::plan(prog, p, nullptr, "hash");

  struct Yes final : runtime::Operator {
    Decision confirm_pause(const runtime::Step&) override { return Decision::resume; }
    Decision on_interrupt(const runtime::Step&) override { return Decision::resume; }
  } yes;

  // Reference: one uninterrupted run.
  RecordingMachine ref(p);
  runtime::Executor ref_ex(job, ref, nullptr, &yes);
  ref_ex.run();
  const auto total = static_cast<long>(ref.log.size());
  const std::string ref_state = hal::to_json(ref.state());
  REQUIRE(ref.state().last.stmt >= 0);  // the comparison below checks the committed tag too

  // Crash before every motion in turn (the motion did not happen), and after every motion
  // before its commit (it happened; the reset and the home are already saved), then resume:
  // each motion is done exactly once, so the end state, counters, clock and tag are the same.
  for (const bool before_commit : {false, true}) {
    for (long crash = 0; crash < total; ++crash) {
      INFO((before_commit ? "crash between motion " : "crash before motion ") << crash << " (" << ref.log[crash]
                                                                              << ")" << (before_commit ? " and its commit" : ""));
      TempDir dir("resume");
      const std::string state = dir.file("state.json");
      const std::string jpath = dir.file("job.journal");
      {
        RecordingMachine m(p, state);
        (before_commit ? m.crash_before_commit : m.crash_at) = crash;
        auto journal = runtime::Journal::create(jpath, job.sha256, job.steps.size());
        journal.start();
        runtime::Executor ex(job, m, &journal, &yes);
        CHECK_THROWS_AS(ex.run(), RecordingMachine::Crash);
      }
      RecordingMachine m(p, state);
      const auto contents = runtime::Journal::read(jpath, job.sha256);
      auto journal = runtime::Journal::reopen(jpath, contents, job.sha256, job.steps.size());
      journal.start();
      runtime::Executor ex(job, m, &journal, &yes);
      ex.resume(contents);
      REQUIRE(ex.run() == runtime::Executor::Outcome::finished);
      CHECK(hal::to_json(m.state()) == ref_state);
      CHECK(ex.rows_woven() == 3);
      CHECK(runtime::Journal::read(jpath, job.sha256).done.size() == job.steps.size());
    }
  }
}

TEST_CASE("resume: a crash between a row's C lines neither loses nor doubles a release (mrel11)", "[runtime][resume][releases]") {
  // The journal records each W-code statement (begin/done), and each C line is its own statement:
  // a stop after the first C line of a row resumes with the second, once.
  hal::Profile p = hal::Profile::prototype();
  p.warps = 3;
  const auto prog = ProgramBuilder().A().B("010").C("111").C("010").D(0).B("101").C("111").C("010").D(1).E().program();
  const auto job = runtime::plan(prog, p, nullptr, "hash");
  const std::size_t second_c = job.step_of(3);  // statements: A B C C D ...; the row's second C
  REQUIRE(second_c < job.steps.size());
  REQUIRE(job.steps[second_c].op == wcode::Op::release);
  REQUIRE(job.steps[second_c - 1].op == wcode::Op::release);
  RecordingMachine ref(p);
  runtime::Executor(job, ref, nullptr).run();
  CHECK(ref.state().paid_out_mm == std::vector<double>{4.0, 8.0, 4.0});  // s_h 2 mm: warp 2 released 4 times
  // Crash before every motion in turn (it did not happen), and after every motion before its commit
  // (it happened), then resume: the end state is the uninterrupted one, each release paid once.
  const auto total = static_cast<long>(ref.log.size());
  for (const bool before_commit : {false, true}) {
    int between = 0;
    for (long crash = 0; crash < total; ++crash) {
      INFO((before_commit ? "crash between motion " : "crash before motion ") << crash << " (" << ref.log[crash] << ")");
      TempDir dir("resume_c");
      const std::string state = dir.file("state.json");
      const std::string jpath = dir.file("job.journal");
      {
        RecordingMachine m(p, state);
        (before_commit ? m.crash_before_commit : m.crash_at) = crash;
        auto journal = runtime::Journal::create(jpath, job.sha256, job.steps.size());
        journal.start();
        runtime::Executor ex(job, m, &journal);
        CHECK_THROWS_AS(ex.run(), RecordingMachine::Crash);
      }
      const auto contents = runtime::Journal::read(jpath, job.sha256);
      // The first C line done, the second not: the row is cut between its C lines.
      if (contents.done.count(job.steps[second_c - 1].stmt) && !contents.done.count(job.steps[second_c].stmt)) {
        ++between;
        CHECK(contents.in_flight == job.steps[second_c].stmt);
      }
      RecordingMachine m(p, state);
      auto journal = runtime::Journal::reopen(jpath, contents, job.sha256, job.steps.size());
      journal.start();
      runtime::Executor ex(job, m, &journal);
      ex.resume(contents);
      REQUIRE(ex.run() == runtime::Executor::Outcome::finished);
      CHECK(m.state().paid_out_mm == ref.state().paid_out_mm);
      CHECK(hal::to_json(m.state()) == hal::to_json(ref.state()));
    }
    CHECK(between == 1);  // the second C has one motion: one crash point falls inside it
  }
}

TEST_CASE("resume: a state file of another job is refused", "[runtime][resume]") {
  hal::Profile p = hal::Profile::prototype();
  p.warps = 4;
  const auto job = runtime::plan(ProgramBuilder().A().rows(2, 4).E().program(), p, nullptr, "h");
  TempDir dir("foreign");
  const std::string state = dir.file("state.json");
  const std::string jpath = dir.file("job.journal");
  {
    RecordingMachine m(p, state);
    auto journal = runtime::Journal::create(jpath, "h", job.steps.size());
    runtime::Executor ex(job, m, &journal);
    ex.run(1);
  }
  {
    // The machine wove more since (another job ran on it).
    hal::SimMachine m(p, 0, state);
    m.beams().release({1, 0, 0, 0}, 2);
    m.commit(hal::MotionTag{});
  }
  RecordingMachine m(p, state);
  const auto contents = runtime::Journal::read(jpath, "h");
  auto journal = runtime::Journal::reopen(jpath, contents, job.sha256, job.steps.size());
  runtime::Executor ex(job, m, &journal);
  CHECK_THROWS_WITH(ex.resume(contents), Catch::Contains("does not belong to this job"));
}
