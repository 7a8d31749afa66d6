// The operator's console for `weave run`: Ctrl-C handling, the progress display, the command log, pause prompts.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>

#include "weave/runtime/executor.hpp"

namespace weave::runtime {

/// The process-wide Ctrl-C counter. install_interrupt_handler() makes SIGINT increment it
/// (without SA_RESTART, so a blocking prompt read returns EINTR); the executor reads it
/// at safe points. Returns the counter.
std::atomic<int>& install_interrupt_handler();

/// `--log FILE`: one line per event, UTC timestamp with milliseconds first:
///   2026-12-12T08:01:02.345Z done row 3, line 9, D0 (machine 3.2 min)
/// Lines are flushed as written (the log is for people; the journal is the durable record).
class CommandLog {
public:
  /// Opens `path` for appending; throws diag::UserError when it cannot.
  explicit CommandLog(const std::string& path);
  ~CommandLog();
  CommandLog(const CommandLog&) = delete;
  CommandLog& operator=(const CommandLog&) = delete;
  void write(const std::string& text);
  void event(const Event& e, const hal::MachineState& machine);

private:
  std::FILE* f_ = nullptr;
};

/// UTC "YYYY-MM-DDTHH:MM:SS.mmmZ" of now.
std::string utc_timestamp();

/// Progress after every row: on a terminal one line redrawn in place
///   row 12/138 [##----------------------]   8.7%  elapsed 0:00:12  ETA 0:02:05  (machine time 12.7 of 140.8 min)
/// otherwise one plain line per row. ETA is wall time: machine time left / speed when
/// pacing, else extrapolated from this run's rows.
class Progress {
public:
  Progress(const Job& job, std::FILE* out, bool terminal, double speed);
  /// The whole job's estimated time in seconds, in-lays included (a dry run's
  /// estimated_minutes x 60), and the profile's time per in-lay; without it the total is
  /// extrapolated per row. The line counts the job's time as runtime::job_seconds does.
  void set_estimate(double job_total_s, double inlay_s);
  void event(const Event& e, const Executor& ex, const hal::MachineState& machine);
  /// Ends the in-place line (terminal) before other output.
  void finish();

private:
  const Job& job_;
  std::FILE* out_;
  bool terminal_;
  double speed_;
  double machine_total_s_ = 0;
  double inlay_s_ = 0;
  std::chrono::steady_clock::time_point t0_;
  int rows_at_start_ = -1;
  bool drawn_ = false;
};

/// Answers pauses and Ctrl-C on the controlling terminal (/dev/tty), or automatically
/// with --yes (logged). Without a terminal and without --yes a W-code pause stops the
/// job (with a message saying to pass --yes), and Ctrl-C (SIGINT) stops and parks.
class ConsoleOperator final : public Operator {
public:
  ConsoleOperator(bool auto_continue, std::atomic<int>& interrupts, std::FILE* out, CommandLog* log);
  Decision confirm_pause(const Step& pause) override;
  Decision on_interrupt(const Step& next) override;
  /// Why the last pause was not confirmed ("" when it was).
  const std::string& refusal() const { return refusal_; }

private:
  /// Asks `question` on the terminal and stores the answer line; false on EOF, on a
  /// second Ctrl-C, or when there is no terminal.
  bool ask(const std::string& question, std::string& answer);
  bool auto_;
  std::atomic<int>& interrupts_;
  std::FILE* out_;
  CommandLog* log_;
  std::string refusal_;
};

}  // namespace weave::runtime
