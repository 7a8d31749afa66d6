// The interpreter: runs a lowered job on a HAL backend with host-side precondition checks, journal and resume.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "weave/hal/machine.hpp"
#include "weave/runtime/journal.hpp"
#include "weave/runtime/plan.hpp"

namespace weave::runtime {

/// Something the operator must decide. Implemented by the CLI (terminal prompt, --yes)
/// and by the REPL; called on the runtime thread at safe points only.
class Operator {
public:
  virtual ~Operator() = default;
  enum class Decision { resume, pause, stop };
  /// A W-code pause (@pause, @inlay) before `pause.row`: resume = the operator has done what
  /// it asks; pause = return from run() before it (asked again next time); stop = stop the
  /// job and park.
  virtual Decision confirm_pause(const Step& pause) = 0;
  /// Ctrl-C was pressed once; the machine is at rest before `next`: resume the run,
  /// pause it (run() returns `paused`, nothing moves) or stop it (the machine is parked).
  virtual Decision on_interrupt(const Step& next) = 0;
};

/// The operator of dry runs and replays: every pause and interruption is resumed at once.
class AlwaysResume final : public Operator {
public:
  Decision confirm_pause(const Step&) override { return Decision::resume; }
  Decision on_interrupt(const Step&) override { return Decision::resume; }
};

/// What the executor tells its observers (log, progress bar, REPL).
struct Event {
  enum class Kind { start, resume, begin, done, pause, stop, violation, fault };
  Kind kind = Kind::start;
  const Step* step = nullptr;  ///< the step concerned, when there is one
  std::string text;            ///< a human sentence
};

/// How a resume found the job (reported in the run report).
struct ResumeInfo {
  bool resumed = false;
  int sessions = 0;                       ///< runs that used the journal before this one
  std::size_t steps_already_done = 0;
  int rows_already_woven = 0;
  std::optional<std::size_t> in_flight;   ///< step index of the command that was in flight
  int in_flight_motions_done = 0;         ///< motions of it the machine had completed
  std::string in_flight_action;           ///< "finished" (continued), "redone" (none had happened), "completed" (all had)
  bool torn_tail = false;
  bool after_reset = false;               ///< the machine's controller had been reset: re-homed, counts carried over
};

/// How to resume.
struct ResumeOptions {
  /// The operator confirmed that the machine was checked after its controller was reset:
  /// reset and home it, give it the journal's counts, continue (docs/runtime.md).
  bool after_reset = false;
  /// The command that continues after a reset, quoted in the refusal that asks for it.
  std::string after_reset_command;
};

/// Executes `job` on `machine`, one step at a time, in order. Before every motion the
/// host checks the motion against its model of the machine (hal::refusal plus the
/// job-level rules, e.g. a D needs this row's B); a violation moves nothing, stops the
/// job with a located UserError naming the row and command. A hal::Fault from the
/// backend stops the job the same way. After each motion the host compares its model
/// with what the machine reports and commits the motion's tag to the machine; with a
/// journal, `begin` is durable before a command's first motion and `done` after its last.
class Executor {
public:
  using Observer = std::function<void(const Event&)>;
  Executor(const Job& job, hal::Machine& machine, Journal* journal = nullptr, Operator* op = nullptr,
           Observer observer = {});

  /// Positions the executor after what `contents` records, asking the machine how far an
  /// in-flight command got (its committed tag) and checking the machine's thread
  /// accounting against the journal. Throws diag::UserError when they disagree. A machine
  /// whose controller was reset since the journal's last session (Machine::boot_id differs
  /// from the journal's) is refused with what to check and `options.after_reset_command`;
  /// with `options.after_reset` it is reset, homed on the job's shuttle side and given the
  /// journal's counts (Machine::adopt_counts), its pose is restored, and the job goes on with
  /// the first command not recorded done (the one in flight is done again).
  void resume(const JournalContents& contents, const ResumeOptions& options = {});

  enum class Outcome { finished, rows_reached, paused, stopped };
  /// Runs until the job ends, `max_rows` more rows are woven (< 0: no limit), or the
  /// operator pauses or stops it (a stop parks the machine). Checks `interrupts` at every
  /// safe point: 1 = ask the operator, >= 2 (a second Ctrl-C) = stop and park at once.
  Outcome run(int max_rows = -1);

  /// Executes one operator motion outside the job (REPL raw commands) with the same
  /// host-side checks; throws diag::UserError on a violation or fault.
  void operator_motions(const std::vector<hal::Motion>& motions, const std::string& what);

  const Job& job() const { return job_; }
  std::size_t position() const { return pos_; }
  bool finished() const { return pos_ >= job_.steps.size(); }
  int rows_woven() const { return rows_; }
  const hal::MachineState& model() const { return model_; }
  const ResumeInfo& resume_info() const { return resume_; }
  /// Machine time spent on interruptions of this job (parks of stops, restoring the
  /// machine's pose on resume), this session and earlier ones (from the journal). The job's
  /// own machine time is the machine clock minus this.
  double interruption_seconds() const { return interruption_s_; }
  /// The operator's stop reason when run() returned stopped, else "".
  const std::string& stop_reason() const { return stop_reason_; }
  /// Moves the executor to step `step_index` after the machine has been put into the
  /// matching state (REPL goto on the simulator); the rows before it count as woven.
  void seek(std::size_t step_index);

  /// Ctrl-C counter shared with the signal handler (console.hpp); tests may set it.
  std::atomic<int>* interrupts = nullptr;
  /// Called at every safe point before `interrupts` is read (the REPL polls the terminal
  /// for a typed `pause` here). May increment `interrupts`.
  std::function<void()> at_safe_point;

private:
  /// A test hook (docs/testing.md): the environment variable WEAVE_TEST_KILL=perform:N or
  /// commit:N makes the process SIGKILL itself right after this session's N-th motion was
  /// performed (before its commit) or committed, so that kill tests stop at points the
  /// program reaches whatever the machine's speed. Unset (the normal case): never fires.
  struct KillPoint {
    enum class At { never, perform, commit };
    At at = At::never;
    long motion = 0;
    static KillPoint from_environment();
    void reached(At point, long motion_count) const;
  };

  void execute(const Step& step, std::size_t from_motion);
  void check(const Step* step, const hal::Motion& m, const std::string& where);
  void move(const Step* step, const hal::Motion& m, const hal::MotionTag& tag, const std::string& where);
  void stop_and_park(const std::string& why);
  /// The machine as the journal's first `pos` steps leave it (clock included), and the rows
  /// they weave and the row whose shed stands.
  hal::MachineState replay_done(std::size_t pos, int& rows, int& shed) const;
  /// The controller-reset check of resume(): refuses a reset machine unless the operator
  /// confirmed; then resets, homes and gives it `done` (the journal's counts). Returns
  /// whether it recovered; `reported` is then the machine's state after it.
  bool recover_after_reset(const JournalContents& c, const ResumeOptions& options, std::size_t pos, int rows,
                           const hal::MachineState& done, std::int64_t last_done_cmd, hal::MachineState& reported);
  void emit(Event::Kind kind, const Step* step, std::string text);

  const Job& job_;
  hal::Machine& machine_;
  Journal* journal_;
  Operator* operator_;
  Observer observer_;
  hal::MachineState model_;
  std::size_t pos_ = 0;
  std::size_t resume_motion_ = 0;  ///< first motion of steps[pos_] still to do (after a resume)
  bool resume_begun_ = false;      ///< steps[pos_]'s begin record is already in the journal
  int rows_ = 0;
  int shed_row_ = -1;              ///< row whose B formed the current shed
  ResumeInfo resume_;
  std::string stop_reason_;
  double interruption_s_ = 0;
  double rehome_s_ = 0;  ///< machine time of re-homing after a controller reset (this resume)
  long motions_ = 0;               ///< motions performed by this session
  KillPoint kill_;
};

}  // namespace weave::runtime
