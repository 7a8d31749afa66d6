// The warps and rows limits of the machine, checked in one place for surfaces and charts alike.
#include "weave/pipeline/fit_to_machine.hpp"

#include <cmath>

#include <fmt/core.h>

#include "weave/diag/numbers.hpp"

namespace weave::pipeline {

void fit_warps(const std::string& piece, int warps, const lang::Machine& machine, const diag::Location& where,
               const std::string& detail, const std::string& hint) {
  if (warps <= machine.warps) return;
  throw diag::UserError(diag::Diagnostic::at(
      diag::Severity::error, where,
      fmt::format("piece `{}` needs {} warp threads{} but machine `{}` has {}{}", piece, warps, detail, machine.name,
                  machine.warps, hint)));
}

void fit_isocurves(const geom::SurfaceJob& job, const geom::WarpCurves& curves, const lang::Machine& machine) {
  const int warps = static_cast<int>(curves.curves.size());
  if (warps == 0) return;  // "narrower than one stitch width" is the geometry's own error
  fit_warps(job.piece, warps, machine, job.surface.where,
            fmt::format(" (distance {} to {} at {} stitch width)", diag::number(curves.curves.front().distance_mm, 1),
                        diag::mm(curves.curves.back().distance_mm), diag::mm(job.stitch_width_mm)),
            // The reed fixes the stitch width: suggest only what the recipe can change.
            fmt::format("; the reed fixes the stitch width at {}, so make the surface smaller (about {} % of its "
                        "size{}), turn the source so that the warps run along the surface's longer side, or use a "
                        "machine with more warps (e.g. `machine wide : {} {{ warps = {} }}`)",
                        diag::mm(machine.reed_pitch_mm),
                        diag::number(std::floor(100.0 * machine.warps / warps), 0),
                        job.surface.kind == geom::SurfaceKind::mesh_file
                            ? fmt::format(": multiply the mesh's `scale` by {}",
                                          diag::number(std::floor(100.0 * machine.warps / warps) / 100, 2))
                            : "",
                        machine.name, warps));
}

void fit_rows(const std::string& piece, int rows, const lang::Machine& machine, const diag::Location& where) {
  if (rows <= machine.max_rows) return;
  throw diag::UserError(diag::Diagnostic::at(
      diag::Severity::error, where,
      fmt::format("piece `{}` needs {} weft rows but machine `{}` weaves at most {}", piece, rows, machine.name,
                  machine.max_rows)));
}

void fit_mesh_extent(const lang::Piece& piece, double extent_mm, const lang::Machine& machine) {
  // The same estimate the analyzer makes for a parametric surface from the catalogue's extent:
  // a geodesic across a mesh is taken as 1.5 times its bounding box's largest side.
  const double rows = extent_mm * 1.5 / piece.stitch_height_mm;
  if (!(rows > machine.max_rows)) return;
  throw diag::UserError(diag::Diagnostic::at(
      diag::Severity::error, piece.stitch_height_where,
      fmt::format("stitch height {} would need about {} for this surface; machine `{}` weaves at most {} "
                  "(use a larger stitch height)",
                  diag::mm(piece.stitch_height_mm), diag::count(std::llround(rows), "row"), machine.name, machine.max_rows)));
}

}  // namespace weave::pipeline
