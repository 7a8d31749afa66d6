// The operator's console for `weave run`: Ctrl-C handling, the progress display, the command log, pause prompts.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>

#include "weave/diag/atomic_file.hpp"
#include "weave/runtime/executor.hpp"

namespace weave::runtime {

/// The process-wide Ctrl-C counter. install_interrupt_handler() makes SIGINT increment it
/// (without SA_RESTART, so a blocking prompt read returns EINTR); the executor reads it
/// at safe points. Returns the counter.
std::atomic<int>& install_interrupt_handler();

/// For `weave run`: SIGTERM and SIGHUP (a service stop, a closed terminal) stop the run
/// like a second Ctrl-C: at the next safe point, without a question, parked, journaled and
/// reported, with the same message and exit status as a Ctrl-C stop. Installs the Ctrl-C
/// handler too and returns the same counter.
std::atomic<int>& install_stop_handlers();

/// `--log FILE`: one line per event, UTC timestamp with milliseconds first:
///   2026-12-12T08:01:02.345Z done row 3, line 9, D0 (machine 3.2 min)
/// Lines are flushed as written (the log is for people; the journal is the durable record).
class CommandLog {
public:
  /// Opens `path` for appending through diag::OutputStream (Mode::append: checked before the
  /// job, symlinks followed, devices written in place, a folder refused); throws
  /// diag::UserError ("PATH: error: cannot write file: why") when it cannot.
  explicit CommandLog(const std::string& path);
  ~CommandLog();
  CommandLog(const CommandLog&) = delete;
  CommandLog& operator=(const CommandLog&) = delete;
  /// A write error (a full disk) does not stop the machine: it is remembered, later lines
  /// are skipped, and error() says it (the CLI then exits 1).
  void write(const std::string& text);
  void event(const Event& e, const hal::MachineState& machine);
  /// "" while every line was written; else why the log is incomplete.
  const std::string& error() const { return error_; }

private:
  diag::OutputStream out_;
  std::string path_;
  std::string error_;
};

/// UTC "YYYY-MM-DDTHH:MM:SS.mmmZ" of now.
std::string utc_timestamp();

/// Progress after every row: on a terminal one line redrawn in place
///   row 12/138 [##----------------------]   8.7%  elapsed 0:00:12  ETA 0:02:05  (machine time 12.7 of 140.8 min)
/// otherwise (a file, a pipe, TERM=dumb) plain lines, throttled: the first row, then at most
/// one line every `interval_s` seconds of wall time, and the last row woven (at the end of
/// the job or when it stops). ETA is wall time: machine time left / speed when pacing, else
/// extrapolated from this run's rows.
class Progress {
public:
  Progress(const Job& job, std::FILE* out, bool terminal, double speed, double interval_s = 5.0);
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
  double interval_s_;
  double machine_total_s_ = 0;
  double inlay_s_ = 0;
  std::chrono::steady_clock::time_point t0_;
  double printed_at_s_ = -1;  // wall time of the last plain line, -1 before the first
  std::string held_;           // off a terminal: the latest row's line when it was not printed
  int rows_at_start_ = -1;
  bool drawn_ = false;
};

/// Answers pauses and Ctrl-C on the controlling terminal (/dev/tty), or automatically
/// with --yes (logged). Without a terminal and without --yes a W-code pause stops the
/// job (with a message saying to pass --yes), and Ctrl-C (SIGINT) stops and parks.
class ConsoleOperator final : public Operator {
public:
  /// `quiet` (-q): the --yes "auto-continued" lines go only to the log.
  ConsoleOperator(bool auto_continue, std::atomic<int>& interrupts, std::FILE* out, CommandLog* log, bool quiet = false);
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
  bool quiet_;
  std::string refusal_;
};

}  // namespace weave::runtime
