// The W-code reader and validator (`weave check`): text -> Program, with every error located.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/program.hpp"

namespace weave::wcode {

struct CheckOptions {
  /// Machine width in warps. Unset: `@machine warps=N` in the file, else the prototype's 100.
  std::optional<int> machine_warps;
  /// Where `machine_warps` came from, for the message of a too wide file.
  std::string machine_source = "--machine-warps";
  /// false: the caller judges the width against its own machine (runtime::plan with a
  /// fixed --profile), so the reader applies no width limit.
  bool check_width = true;
  /// Errors kept before the rest are only counted (a closing note says how many).
  std::size_t max_errors = 20;
  /// The machine a row that repeats C is judged against when the file does not say it: its stitch
  /// height maximum (for a file with no `@machine height_max_mm=`) and its s_h (no `@stitch
  /// height_mm=` before the row), named `source` in the messages. `weave check` gives the
  /// prototype profile's, what `weave run` without --profile judges against, and a note at the
  /// first such row says so. Unset: only the header's values are judged (docs/wcode.md, "Rows
  /// with more than one C").
  struct ReleaseDefaults {
    double height_max_mm = 0;
    double stitch_height_mm = 0;
    std::string source;  ///< "the prototype's default"
  };
  std::optional<ReleaseDefaults> release_defaults;
};

/// What a checked program drives.
struct WcodeSummary {
  int rows = 0;           ///< complete B/C/D rows
  int warps = 0;          ///< payload width (0 when no B/C line was readable)
  int machine_warps = 0;  ///< the width limit that was applied
  /// Where that limit came from: "--machine-warps", "@machine at line 3" or "the prototype's default".
  std::string machine_source;
};

struct CheckResult {
  /// Every statement read, in order, with its line (malformed A-E lines included so that
  /// rows keep their place; only trust it when ok()).
  Program program;
  diag::Diagnostics diagnostics;
  WcodeSummary summary;
  bool ok() const { return !diagnostics.has_errors(); }
};

/// Reads and validates W-code text (strict or extended). Never throws for bad input.
/// Accepted: LF or CRLF, blank lines, `; comment` lines, `@directive key=value` lines
/// (unknown directives and keys are warnings). Errors (each FILE:LINE:COL + line + caret):
/// empty file, binary data, unknown commands, payloads that are not binary or not of one
/// width, A-E lines with blanks, a missing A (first) or E (last), anything but comments
/// after E, rows not in B C D order, a row with no bits, D not alternating, a warp lifted
/// (B=1) while held (C=0), a width beyond the machine, bad directive syntax or values.
CheckResult check_wcode(const diag::SourceFile& src, const CheckOptions& options = {});

/// check_wcode, throwing diag::UserError with the diagnostics when there is an error.
/// Warnings are dropped; call check_wcode to see them.
Program read_wcode(const diag::SourceFile& src, const CheckOptions& options = {});

/// Loads a file and reads it (UserError when it cannot be read or is invalid).
Program load_wcode(const std::string& path, const CheckOptions& options = {});

/// Validates an in-memory program against the structural rules (the same pass check_wcode
/// runs after reading), on its statements: nothing is written out and read back. The
/// diagnostics are named `name`, at the statements' lines (0 for a built program).
CheckResult check_program(const Program& p, const CheckOptions& options = {}, const std::string& name = "<program>");

}  // namespace weave::wcode
