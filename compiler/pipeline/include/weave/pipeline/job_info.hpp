// Stage "job info": what the W-code says about the job beyond the weaving map (machine, @timing, materials, in-lays).
#pragma once

#include <string>
#include <vector>

#include "weave/hal/profile.hpp"
#include "weave/lang/recipe.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::pipeline {

/// The recipe's machine as the one machine model (name, warps, reed pitch, phase timings).
hal::Profile profile_of(const lang::Machine& machine);

/// The `@timing` directive of `profile` (its phases in whole ms), one of the W-code's header
/// directives: the runtime builds its hal::Profile from it, so compile, check and run
/// estimate one job with one model.
wcode::Directive timing_directive(const hal::Profile& profile);

/// The job information of piece `p` woven as `weaving` on `machine`: @job, @machine,
/// @timing (a header directive), @stitch, @warp (warp_materials, one per warp), @weft,
/// @row weft lengths, in-lays and a comment naming the recipe. Throws diag::UserError,
/// located at the row, for an in-lay that does not lie between two weft rows.
/// `row_weft_mm` (one per knitting row, or empty) is each row's weft length on the surface:
/// weaving row i + 1 lays knitting row i's, the set-up row 1 lays row 2's. Empty (a chart, which
/// has no surface): s_w x the row's stitches. `row_turns` (one per weaving row, or empty) is
/// where each row's weft turns (`@row first= last=`); empty (a chart) writes none.
wcode::JobInfo job_info(const lang::Recipe& recipe, const lang::Piece& p, const lang::Machine& machine,
                        const wcode::WeavingMap& weaving, const std::vector<std::string>& warp_materials,
                        const std::vector<double>& row_weft_mm = {},
                        const std::vector<wcode::RowTurns>& row_turns = {});

}  // namespace weave::pipeline
