// Stage "fit to the machine": the one check that a piece's warps and weft rows fit the loom it is compiled for.
#pragma once

#include <string>

#include "weave/diag/diagnostics.hpp"
#include "weave/geom/job.hpp"
#include "weave/geom/warp_curves.hpp"
#include "weave/lang/recipe.hpp"

namespace weave::pipeline {

/// Throws diag::UserError at `where` (the piece's `surface =` or `knitmap =`) when `warps`
/// warp threads do not fit `machine`. `detail` follows the count in the message (for a
/// surface: the distance range and stitch width), `hint` ends it (what to change).
/// Surfaces call it right after the isocurves, before the passes that follow them.
void fit_warps(const std::string& piece, int warps, const lang::Machine& machine, const diag::Location& where,
               const std::string& detail, const std::string& hint);

/// fit_warps for a surface's isocurves (at job.surface.where), naming their distance range
/// and the stitch width, and what to change.
void fit_isocurves(const geom::SurfaceJob& job, const geom::WarpCurves& curves, const lang::Machine& machine);

/// Throws diag::UserError at `where` when `rows` weft rows exceed machine.max_rows.
void fit_rows(const std::string& piece, int rows, const lang::Machine& machine, const diag::Location& where);

/// What a surface job will cost, estimated from its measure before the geometry runs.
struct JobEstimate {
  double rows = 0;          ///< weft rows: 1.5 x the largest side / s_h (a geodesic across the piece)
  double warps = 0;         ///< warp threads: the stitches over the rows
  double cells = 0;         ///< stitches: the area over s_w x s_h
  double field_faces = 0;   ///< triangles the geodesic field is solved on
  double bytes = 0;         ///< peak memory of the compile (measured per triangle and per cell)
};
JobEstimate estimate_job(const lang::Piece& piece, const geom::SurfaceMeasure& m);

/// The most memory a compile may plan to use: half the machine's memory, at most 8 GiB, and
/// at most half the address-space limit (ulimit -v) when one is set.
double memory_budget_bytes();

/// The size guard, called before the surface is meshed at the stitch scale (a mesh file right
/// after it is read): throws diag::UserError at the piece's `stitch` when the estimate needs
/// more memory than memory_budget_bytes() (with the numbers and what to change), or, for a
/// mesh, more weft rows than the machine weaves (parametric surfaces get that check in the
/// analyzer). For a mesh file it adds to `notes` the piece's size with its unit, and a warning
/// suggesting `units = cm`/`m` (or `scale = 25.4` for inches) when the size is implausible for
/// the machine: fewer than 16 warps across, or larger than twice what it can weave either way.
void fit_surface(const lang::Piece& piece, const geom::SurfaceMeasure& m, const lang::Machine& machine,
                 std::vector<diag::Diagnostic>& notes);

}  // namespace weave::pipeline
