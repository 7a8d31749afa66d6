// Weaving map + job metadata -> extended W-code Program; and the strict lowering.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "weave/wcode/isa.hpp"
#include "weave/wcode/program.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::wcode {

/// What the compiler knows about a job beyond the weaving map. Every field is
/// optional: an empty/unset one writes no directive.
struct JobInfo {
  std::string piece;   ///< @job piece=
  std::string source;  ///< @job source= (recipe or chart the job came from)

  /// @machine name= warps= pitch_mm=. `warps` is the width limit `weave check` applies
  /// (0 = none written); an empty name and warps 0 write no @machine line at all.
  std::string machine_name = "prototype";
  int machine_warps = kPrototypeWarps;
  std::optional<double> pitch_mm = kPrototypePitchMm;
  /// @machine height_min_mm= height_max_mm=: the machine's stitch height range, written only
  /// when set (the job's pipeline sets them when they differ from the prototype's 0.5..4 mm, or
  /// when a row repeats C, whose limit they are: docs/wcode.md).
  std::optional<double> stitch_height_min_mm;
  std::optional<double> stitch_height_max_mm;

  std::optional<double> stitch_width_mm;   ///< @stitch width_mm=
  std::optional<double> stitch_height_mm;  ///< @stitch height_mm= (release per C bit)

  /// Material of warp j at [j-1]; empty = none, else exactly one entry per warp (M+1).
  /// Empty strings are skipped.
  std::vector<std::string> warp_materials;
  std::string weft_material;  ///< @weft material= before A

  /// Weft length of weaving row i at [i-1] in mm; empty = none, else one per row (N+1).
  std::vector<double> row_weft_length_mm;

  /// Where weaving row i's weft turns at [i-1] (`@row first= last=`); empty = none, else one
  /// per row (N+1); a row with first 0 (it releases nothing) gets none. A row's releases
  /// outside first..last are floats: released, not woven.
  std::vector<RowTurns> row_turns;

  /// Pause for the operator to lay in `material` after weaving row `after_row`
  /// (0 = before row 1; at most N, since there is no row after N+1): an `@inlay`
  /// line right before the next row's lines.
  struct Inlay {
    int after_row = 0;
    std::string material;
  };
  std::vector<Inlay> inlays;

  std::vector<std::string> comments;  ///< free `;` lines at the top (after @wcode)

  /// More job-level directives (e.g. @timing), written right after @machine.
  std::vector<Directive> header_directives;
};

/// The extended program for `w`:
///   @wcode version=1, comments, @job, @machine, header_directives, @stitch, @warp..., @weft, a comment with the sizes,
///   A, then per weaving row i: @inlay (if any after row i-1), @row index=i [length_mm=] stitches= [first= last=],
///   B (1 = magenta), then max(1, w.row_releases(i)) C lines (line k: 1 where w.releases(i, j) >= k, so
///   0 = blue, and a warp releasing n stitch heights is 1 in the first n), D (w.shuttle(i)); then E.
/// lower_to_strict(make_program(w, job)) is the paper's strict W-code of w.
/// Preconditions (InternalError when broken): vector sizes as documented, inlay rows in 0..N.
/// Postcondition (checked): the program passes check_program with a limit of max(width, machine).
Program make_program(const WeavingMap& w, const JobInfo& job = {});

/// Only the A-E instructions of `p`, in order (a machine that skips everything else sees the same job).
Program lower_to_strict(const Program& p);

}  // namespace weave::wcode
