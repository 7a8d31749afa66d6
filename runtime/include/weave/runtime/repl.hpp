// The REPL for stepping a job by hand at the machine: commands, status, the weaving map, raw motions.
#pragma once

#include <atomic>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "weave/hal/machine.hpp"
#include "weave/runtime/executor.hpp"
#include "weave/runtime/plan.hpp"

namespace weave::runtime {

/// One REPL session over `machine`, optionally with a job. Commands (see help()):
///   step [n]   weave n rows (default 1)        run      weave to the end or the next pause
///   pause      typed during a run on a terminal (or Ctrl-C): pause at the next row
///   status     `row: K/N`, then the machine state
///   show       weaving map around the current row (coloured when `color`)
///   goto ROW   simulator only: put the machine in the state before row ROW
///   lift BITS  raw B     release BITS  raw C    shuttle left|right  raw D (row motions)
///   home       reset + home (raw A)             park     park the machine
///   estop      emergency stop (latches a fault) help     quit|exit
/// Every motion goes through the executor's host-side checks.
class Repl {
public:
  Repl(std::optional<Job> job, hal::Machine& machine, std::FILE* out, std::FILE* err, bool color);
  ~Repl();
  /// Runs one command line; returns false when the session should end. Errors are printed
  /// to `err` and counted (failures()).
  bool execute(const std::string& line);
  int failures() const { return failures_; }
  /// The Ctrl-C counter consulted during step/run (a press pauses at the next row).
  void set_interrupts(std::atomic<int>* counter);
  /// On a terminal: while a step/run is going, lines typed at the terminal are read at
  /// every row boundary: `pause` (or Ctrl-C) pauses, `status` prints the status, `estop`
  /// stops at once (from the next motion); anything else is answered "busy".
  void poll_terminal_while_running(bool on) { poll_terminal_ = on; }

  /// Command names, for completion.
  static const std::vector<std::string_view>& commands();
  /// Words that may follow `command` (e.g. left/right after shuttle), for completion.
  static std::vector<std::string_view> arguments(std::string_view command);

private:
  bool dispatch(const std::vector<std::string>& words);
  void advance(int rows);
  void status();
  void show();
  void go_to(int row);
  void poll_input();
  std::vector<hal::Motion> raw_row(hal::Side to) const;
  hal::WarpBits parse_bits(const std::string& word) const;

  struct RowOperator;
  std::optional<Job> job_;
  Job empty_;
  hal::Machine& machine_;
  std::FILE* out_;
  std::FILE* err_;
  bool color_;
  std::unique_ptr<RowOperator> operator_;
  std::unique_ptr<Executor> ex_;
  std::atomic<int>* interrupts_ = nullptr;
  int failures_ = 0;
  bool poll_terminal_ = false;
};

/// Reads commands until quit or end of input: with libedit (line editing, history in
/// $HOME/.weave_history, Tab completion) when `terminal`, else plain lines from stdin
/// without a prompt (scripts). Returns the exit code: 0, or 1 when a command failed in a
/// non-terminal session.
int run_repl(Repl& repl, bool terminal);

}  // namespace weave::runtime
