// The W-code job information of a piece; the machine's timings go in as the `@timing` header directive.
#include "weave/pipeline/job_info.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "weave/diag/numbers.hpp"

namespace weave::pipeline {
namespace {

std::string whole_ms(double x) { return fmt::format("{:.0f}", std::round(x)); }

}  // namespace

hal::Profile profile_of(const lang::Machine& m) {
  hal::Profile p;
  p.name = m.name;
  p.warps = m.warps;
  p.stitch_width_mm = m.reed_pitch_mm;
  p.stitch_height_min_mm = m.stitch_height_min_mm;
  p.stitch_height_max_mm = m.stitch_height_max_mm;
  const lang::MachineTimings& t = m.timings;
  p.set_phases({t.init_ms, t.lift_ms, t.release_ms_per_mm, t.shuttle_ms, t.beat_ms, t.end_ms, t.inlay_ms});
  return p;
}

wcode::Directive timing_directive(const hal::Profile& profile) {
  const hal::PhaseTimings t = profile.phases();
  return wcode::Directive{"timing",
                          {{"init_ms", whole_ms(t.init_ms)},
                           {"lift_ms", whole_ms(t.lift_ms)},
                           {"release_ms_per_mm", whole_ms(t.release_ms_per_mm)},
                           {"shuttle_ms", whole_ms(t.shuttle_ms)},
                           {"beat_ms", whole_ms(t.beat_ms)},
                           {"end_ms", whole_ms(t.end_ms)},
                           {"inlay_ms", whole_ms(t.inlay_ms)}},
                          0};
}

wcode::JobInfo job_info(const lang::Recipe& r, const lang::Piece& p, const lang::Machine& machine,
                        const wcode::WeavingMap& weaving, const std::vector<std::string>& warp_materials,
                        const std::vector<double>& row_weft_mm, const std::vector<wcode::RowTurns>& row_turns) {
  const int rows = weaving.rows();
  wcode::JobInfo job;
  job.piece = p.name;
  job.source = r.path;
  job.machine_name = machine.name;
  job.machine_warps = machine.warps;
  job.pitch_mm = machine.reed_pitch_mm;
  const hal::Profile prototype = hal::Profile::prototype();
  // A row that repeats C is within the machine's stitch_height_max only as compiled for it: the
  // W-code carries that limit, so that `weave check` applies it too, not only `weave run`.
  bool repeats_c = false;
  for (int i = 1; i <= rows && !repeats_c; ++i) repeats_c = weaving.row_releases(i) > 1;
  if (repeats_c || machine.stitch_height_min_mm != prototype.stitch_height_min_mm ||
      machine.stitch_height_max_mm != prototype.stitch_height_max_mm) {
    job.stitch_height_min_mm = machine.stitch_height_min_mm;
    job.stitch_height_max_mm = machine.stitch_height_max_mm;
  }
  job.header_directives.push_back(timing_directive(profile_of(machine)));
  job.stitch_width_mm = p.stitch_width_mm;
  job.stitch_height_mm = p.stitch_height_mm;
  job.warp_materials = warp_materials;
  job.weft_material = p.weft;
  // The machine's weft control lays `@row length_mm` (Sec. 3.5: the arms "pull its turning point
  // to a demanded position"): on a surface that is the row's length there, which near turns,
  // where the row crosses the warps at an angle, is longer than s_w a stitch. To 0.01 mm.
  WEAVE_ASSERT(row_weft_mm.empty() || static_cast<int>(row_weft_mm.size()) == rows - 1,
               fmt::format("{} row weft lengths for {} knitting rows", row_weft_mm.size(), rows - 1));
  for (int i = 1; i <= rows; ++i)
    job.row_weft_length_mm.push_back(row_weft_mm.empty() ? weaving.stitches(i) * p.stitch_width_mm
                                                         : std::round(100 * row_weft_mm[static_cast<std::size_t>(std::max(i - 2, 0))]) / 100);
  // Where each row's weft turns (the arms' turning points): releases outside are floats.
  WEAVE_ASSERT(row_turns.empty() || static_cast<int>(row_turns.size()) == rows,
               fmt::format("{} row turns for {} weaving rows", row_turns.size(), rows));
  job.row_turns = row_turns;
  // In-lay rows are weft rows (the weaving map's, `@row index=`): one goes in between row R
  // and row R + 1, so R runs from 1 to rows - 1; anything else is refused, never dropped.
  // Every impossible row is reported, not only the first; the rows of one range (one
  // location, consecutive) in one message.
  diag::Diagnostics bad;
  for (const auto& in : p.inlays)
    for (std::size_t k = 0; k < in.after_rows.size(); ++k) {
      const int row = in.after_rows[k];
      if (row >= 1 && row <= rows - 1) {
        job.inlays.push_back({row, in.material});
        continue;
      }
      const diag::Location where = k < in.row_where.size() ? in.row_where[k] : in.where;
      std::size_t last = k;
      while (last + 1 < in.after_rows.size() && in.after_rows[last + 1] == in.after_rows[last] + 1 &&
             (in.after_rows[last + 1] < 1 || in.after_rows[last + 1] > rows - 1) &&
             (last + 1 < in.row_where.size() ? in.row_where[last + 1] : in.where).line == where.line &&
             (last + 1 < in.row_where.size() ? in.row_where[last + 1] : in.where).column == where.column)
        ++last;
      const std::string what = last == k ? fmt::format("an in-lay after weft row {} is", row)
                                         : fmt::format("in-lays after weft rows {} to {} are", row, in.after_rows[last]);
      bad.add(diag::Diagnostic::at(
          diag::Severity::error, where,
          fmt::format("{} impossible: piece `{}` has {} (its knitting map has {}), and an in-lay goes in between two "
                      "weft rows, so it can follow {}",
                      what, p.name, diag::count(rows, "weft row"), rows - 1,
                      rows - 1 >= 1 ? fmt::format("weft rows 1 to {}", rows - 1) : std::string("no weft row"))));
      k = last;
    }
  if (bad.has_errors()) throw diag::UserError(bad);
  std::stable_sort(job.inlays.begin(), job.inlays.end(),
                   [](const auto& a, const auto& b) { return a.after_row < b.after_row; });
  job.comments.push_back(fmt::format("piece {} compiled by weave from {}", p.name, r.path));
  return job;
}

}  // namespace weave::pipeline
