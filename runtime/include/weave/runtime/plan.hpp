// Lowering extended W-code to the machine's motion sequences (paper Sec. 3.1-3.3), with the job's static checks.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "weave/hal/motion.hpp"
#include "weave/hal/profile.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/program.hpp"

namespace weave::runtime {

/// One thing the runtime does, in execution order: a W-code command with its motions,
/// or an operator pause (@pause, @inlay) placed before the row it precedes.
struct Step {
  enum class Kind { command, pause };
  Kind kind = Kind::command;
  std::size_t stmt = 0;       ///< index of the statement in Program::statements (journal key)
  int line = 0;               ///< source line (0 when the program was built in code)
  int row = 0;                ///< 1-based row of a B/C/D, or of the row a pause precedes; 0 for A; rows+1 for E
  wcode::Op op = wcode::Op::init;
  std::string text;           ///< the command as written ("D0", "B0110...") or the directive
  std::string message;        ///< pause: what the operator is asked to do
  std::vector<hal::Motion> motions;

  /// "row 3, line 9, D0" (for messages and logs).
  std::string where() const;
  /// True when the machine is at rest before this step (a row boundary): Ctrl-C pauses here.
  bool safe_point() const { return kind == Kind::pause || op == wcode::Op::lift || op == wcode::Op::end; }
};

/// A lowered job, ready for the executor.
struct Job {
  std::string path;                  ///< the W-code file as the user named it ("" when built in code)
  std::string sha256;                ///< hex digest of the file's bytes (journal header key)
  diag::SourcePtr source;            ///< for located diagnostics (may be null)
  std::vector<Step> steps;
  int rows = 0;                      ///< number of D commands
  int warps = 0;                     ///< width of the job (bits per B/C line)
  double stitch_height_mm = 0;       ///< s_h of the first C (from @stitch or the profile)
  std::vector<double> expected_warp_mm;  ///< per job warp: sum over C of bit x s_h (host's own accounting)
  double expected_weft_mm = 0;       ///< sum over D of the weft paid out

  /// Index into steps of the step for statement `stmt`, or steps.size() when none.
  std::size_t step_of(std::size_t stmt) const;
};

/// A located user error for `step` of `job` (FILE:LINE: error: row K, line L, CMD: message).
diag::UserError job_error(const Job& job, const Step& step, const std::string& message);

/// Lowers `program` for a machine described by `profile`:
///   A        -> reset, home (the shuttle is put on the side the first D starts from)
///   B bits   -> platform down, set solenoids, platform up                    (Sec. 3.1)
///   C bits   -> release the selected warps by s_h, all together              (Sec. 3.2);
///               a row's every C line is its own step (k C lines: k s_h of the warps set in each)
///   D dir    -> reed near heddles, shuttle travel (paying out the row's weft), reed to
///               middle, limiters close, middle blade holds, clamp lifts, reed under clamp,
///               clamp presses, middle blade releases, limiters open, reed back (Sec. 3.3)
///   E        -> park
/// Directives: @stitch height_mm sets s_h from there on (width_mm must equal the machine's
/// reed pitch); @row length_mm sets the next row's weft (default: job width x pitch);
/// @machine warps must fit the machine; @pause and @inlay become operator pauses before the
/// next row. Refuses (diag::UserError, nothing has moved) a job wider than the machine,
/// B/C lines of differing widths, a row whose C lines x s_h exceed the profile's
/// stitch_height_max_mm, and malformed directive values.
/// `source` (may be null) locates diagnostics and names the job; `sha256` is copied into the Job.
Job plan(const wcode::Program& program, const hal::Profile& profile, diag::SourcePtr source = nullptr,
         std::string sha256 = "");

}  // namespace weave::runtime
