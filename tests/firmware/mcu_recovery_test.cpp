// MCU reset recovery on the native firmware: a reset before any motion of a job stops it; --resume then refuses, naming the reset and what to type, and --after-reset (re-home, counts carried over) weaves what an uninterrupted run weaves.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "data_path.hpp"
#include "native_emulator.hpp"
#include "report_compare.hpp"
#include "temp_dir.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/hal/mcu.hpp"
#include "weave/runtime/executor.hpp"
#include "weave/runtime/journal.hpp"
#include "weave/runtime/load.hpp"
#include "weave/runtime/report.hpp"

using namespace weave;

namespace {

class Yes final : public runtime::Operator {
public:
  Decision confirm_pause(const runtime::Step&) override { return Decision::resume; }
  Decision on_interrupt(const runtime::Step&) override { return Decision::resume; }
};

/// The MCU backend, with the MCU reset (and rebooted) just before the motion tagged `at` is sent.
class ResetBefore final : public hal::Machine {
public:
  ResetBefore(hal::McuMachine& m, test::NativeEmulator& emu, hal::MotionTag at) : m_(m), emu_(emu), at_(at) {}
  std::string backend_name() const override { return m_.backend_name(); }
  const hal::Profile& profile() const override { return m_.profile(); }
  hal::Jacquard& jacquard() override { return m_.jacquard(); }
  hal::WarpBeams& beams() override { return m_.beams(); }
  hal::Reed& reed() override { return m_.reed(); }
  hal::Limiters& limiters() override { return m_.limiters(); }
  hal::Clamp& clamp() override { return m_.clamp(); }
  hal::Shuttle& shuttle() override { return m_.shuttle(); }
  const hal::Sensors& sensors() const override { return m_.sensors(); }
  void reset() override { m_.reset(); }
  void home(hal::Side side) override { m_.home(side); }
  void park() override { m_.park(); }
  void estop() noexcept override { m_.estop(); }
  bool faulted() const override { return m_.faulted(); }
  hal::MachineState state() const override { return m_.state(); }
  void commit(const hal::MotionTag& tag) override { m_.commit(tag); }
  std::string boot_id() const override { return m_.boot_id(); }
  bool was_reset() const override { return m_.was_reset(); }
  void adopt_counts(const hal::MachineState& s) override { m_.adopt_counts(s); }
  void tag_next(const hal::MotionTag& tag) override {
    if (tag == at_) {
      emu_.reset_mcu_and_wait();
      fired = true;
    }
    m_.tag_next(tag);
  }
  bool fired = false;

private:
  hal::McuMachine& m_;
  test::NativeEmulator& emu_;
  hal::MotionTag at_;
};

/// What the operator confirms with --after-reset.
runtime::ResumeOptions after_reset() {
  runtime::ResumeOptions o;
  o.after_reset = true;
  return o;
}

/// sample1 on the native emulator, its journal in a scratch folder.
struct Sample1 {
  explicit Sample1(const std::string& name) : dir(name), emu(dir.file("s")) {}

  /// The first session on `m` with a new journal, until `run` returns.
  template <class Run>
  void first_session(hal::Machine& m, Run run) {
    auto journal = runtime::Journal::create(path, job.sha256, job.steps.size());
    runtime::Executor ex(job, m, &journal, &op);
    journal.start();
    journal.machine(m.boot_id());
    run(ex);
  }
  /// A later session: the journal read and reopened, then `run(contents, journal)`.
  template <class Run>
  void next_session(Run run) {
    const auto contents = runtime::Journal::read(path, job.sha256, job.steps.size());
    auto journal = runtime::Journal::reopen(path, contents, job.sha256, job.steps.size());
    run(contents, journal);
  }

  test::TempDir dir;
  test::NativeEmulator emu;
  hal::Profile profile = hal::Profile::prototype();
  runtime::Job job = runtime::load_job(test::data_path("acceptance/knit/sample1.wcode"), profile);
  std::string path = dir.file("job.journal");
  Yes op;
};

}  // namespace

TEST_CASE("mcu recovery: MCU resets at random motions, each continued with --after-reset, weave what an "
          "uninterrupted run weaves",
          "[mcu][reset]") {
  test::TempDir dir("mcu-recovery");
  test::NativeEmulator emu(dir.file("s"));
  hal::Profile profile = hal::Profile::prototype();
  const runtime::Job job = runtime::load_job(test::data_path("acceptance/knit/sample2.wcode"), profile);
  const std::string want = runtime::dry_run(job, profile).report;
  // Every motion of the job after its A, in order; the resets land before six of them.
  std::vector<hal::MotionTag> tags;
  for (const auto& s : job.steps)
    if (s.kind == runtime::Step::Kind::command && s.op != wcode::Op::init)
      for (std::size_t i = 0; i < s.motions.size(); ++i)
        tags.push_back(hal::MotionTag{static_cast<std::int64_t>(s.stmt), static_cast<int>(i)});
  std::mt19937 rng(25);
  std::vector<std::size_t> at(tags.size());
  for (std::size_t i = 0; i < at.size(); ++i) at[i] = i;
  std::shuffle(at.begin(), at.end(), rng);
  at.resize(6);
  std::sort(at.begin(), at.end());

  const std::string path = dir.file("job.journal");
  Yes op;
  std::string report;
  for (std::size_t session = 0; session <= at.size(); ++session) {
    INFO("session " << session);
    hal::McuMachine mcu(profile, emu.device());
    const hal::MotionTag next = session < at.size() ? tags[at[session]] : hal::MotionTag{-2, -2};
    ResetBefore m(mcu, emu, next);
    std::optional<runtime::JournalContents> contents;
    std::optional<runtime::Journal> journal;
    if (session == 0) {
      journal.emplace(runtime::Journal::create(path, job.sha256, job.steps.size()));
    } else {
      contents = runtime::Journal::read(path, job.sha256, job.steps.size());
      journal.emplace(runtime::Journal::reopen(path, *contents, job.sha256, job.steps.size()));
      runtime::ResumeOptions plain;
      plain.after_reset_command = "weave run J --resume --after-reset";
      runtime::Executor refused(job, m, &*journal, &op);
      CHECK_THROWS_WITH(refused.resume(*contents, plain),
                        Catch::Contains("controller was reset") && Catch::Contains("weave run J --resume --after-reset") &&
                            Catch::Contains("Check the machine"));
    }
    runtime::Executor ex(job, m, &*journal, &op);
    if (contents) {
      ex.resume(*contents, after_reset());
      CHECK(ex.resume_info().after_reset);
    }
    journal->start();
    journal->machine(m.boot_id());
    if (session < at.size()) {
      CHECK_THROWS_WITH(ex.run(), Catch::Contains("the MCU was reset"));
      CHECK(m.fired);
      CHECK(m.was_reset());
    } else {
      REQUIRE(ex.run() == runtime::Executor::Outcome::finished);
      report = runtime::report_json(ex, m);
    }
  }
  test::check_same_weaving(want, report);
  const auto r = nlohmann::json::parse(report);
  CHECK(r.at("resumed").at("after_reset") == true);
  CHECK(r.at("interruption_seconds").get<double>() > 0);  // every re-homing is interruption time
}

TEST_CASE("mcu recovery: --after-reset on a machine that was not reset is refused", "[mcu][reset]") {
  Sample1 s("mcu-no-reset");
  {
    hal::McuMachine m(s.profile, s.emu.device());
    s.first_session(m, [](runtime::Executor& ex) { REQUIRE(ex.run(3) == runtime::Executor::Outcome::rows_reached); });
  }
  hal::McuMachine m(s.profile, s.emu.device());
  s.next_session([&](const runtime::JournalContents& contents, runtime::Journal& journal) {
    runtime::Executor ex(s.job, m, &journal, &s.op);
    CHECK_THROWS_WITH(ex.resume(contents, after_reset()), Catch::Contains("was not reset"));
    runtime::Executor plain(s.job, m, &journal, &s.op);
    plain.resume(contents);
    CHECK(plain.run() == runtime::Executor::Outcome::finished);
    CHECK(plain.rows_woven() == s.job.rows);
  });
}

TEST_CASE("mcu recovery: a reset during A, continued as printed (--after-reset), weaves the whole job", "[mcu][reset]") {
  Sample1 s("mcu-reset-a");
  {
    hal::McuMachine mcu(s.profile, s.emu.device());
    ResetBefore m(mcu, s.emu, hal::MotionTag{static_cast<std::int64_t>(s.job.steps.front().stmt), 1});  // before the home
    s.first_session(m, [](runtime::Executor& ex) { CHECK_THROWS_WITH(ex.run(), Catch::Contains("the MCU was reset")); });
  }
  hal::McuMachine m(s.profile, s.emu.device());
  s.next_session([&](const runtime::JournalContents& contents, runtime::Journal& journal) {
    runtime::Executor ex(s.job, m, &journal, &s.op);
    ex.resume(contents, after_reset());  // nothing to carry over: A resets and homes anyway
    REQUIRE(ex.run() == runtime::Executor::Outcome::finished);
    test::check_same_weaving(runtime::dry_run(s.job, s.profile).report, runtime::report_json(ex, m));
  });
}
