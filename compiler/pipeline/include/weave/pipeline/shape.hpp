// Stage "shape": a piece's knitting map, from its surface (geometry and compiler passes) or its hand-drawn chart.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "weave/compiler/source_choice.hpp"
#include "weave/compiler/stitch_output.hpp"
#include "weave/compiler/warp_result.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/geom/cut_dart.hpp"
#include "weave/geom/job.hpp"
#include "weave/lang/recipe.hpp"
#include "weave/wcode/knit_map.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::pipeline {

/// What a piece's shape produced: its knitting map and, for surfaces, the warp isocurves.
struct Shape {
  wcode::KnitMap map;
  wcode::WeavingMap weaving;  ///< surfaces: from the stitch mesh; charts: empty (Steps 1-5 in the driver)
  std::string lengths_png;    ///< surfaces: `<piece>.lengths.png`
  std::vector<compiler::WarpResult> warps;  ///< one per warp for surfaces; empty for charts
  std::vector<geom::PassTiming> timings;
  std::map<std::string, double> stats;
  diag::Location where;  ///< the piece's `surface =` or `knitmap =`
  std::optional<compiler::KnittedMesh> stitch_mesh;  ///< surfaces: the stitch mesh as knitted, for the piece's page
  std::vector<double> row_weft_mm;  ///< surfaces: per knitting row, its weft's length on the surface; charts: empty
  std::vector<wcode::RowTurns> row_turns;  ///< surfaces: per weaving row, the warps its weft turns at; charts: empty
  std::optional<geom::SourceSpec> source;       ///< surfaces: the source the map was built from (never automatic)
  std::optional<compiler::SourceChoice> choice; ///< surfaces with `source = auto`: what was chosen and why
  std::vector<geom::DartRecord> darts;          ///< surfaces: every dart cut, explicit ones first
};

/// The geometry job of a surface piece: surface (mesh path resolved against the recipe,
/// mm_per_unit = units x scale, parameters in mm and degrees), source, darts, stitch,
/// debug folder and dump. `machine` (when given) gives the floats' most releases a row (its
/// stitch_height_max; without it one a row) and, for `source = auto`, bounds the candidates'
/// warps and rows. Precondition: `piece.surface` is set.
geom::SurfaceJob surface_job(const lang::Piece& piece, const std::string& debug_dir = {},
                             const std::string& dump_after = {}, const lang::Machine* machine = nullptr);

/// The shape of `piece`: for a surface, the surface pipeline with the warps fitted to
/// `machine` right after the isocurves (fit_isocurves); for a chart, the chart read and
/// its rules checked. Warnings are appended to `warnings`. Throws diag::UserError.
/// Postcondition (checked): the map keeps the knitting-map rules.
Shape make_shape(const lang::Piece& piece, const lang::Machine& machine, const std::string& debug_dir,
                 const std::string& dump_after, diag::Diagnostics& warnings);

}  // namespace weave::pipeline
