// The surface pipeline's contract: a geom::SurfaceJob in, a knitting map with its warp list out.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "weave/compiler/sample_warps.hpp"
#include "weave/compiler/source_choice.hpp"
#include "weave/compiler/stitch_output.hpp"
#include "weave/compiler/warp_result.hpp"
#include "weave/geom/choose_source.hpp"
#include "weave/geom/job.hpp"
#include "weave/geom/warp_curves.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/knit_map.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace weave::compiler {

using geom::DartSpec;
using geom::PassTiming;
using geom::Point3;
using geom::SourceKind;
using geom::SourceSpec;
using geom::SurfaceJob;
using geom::SurfaceKind;
using geom::SurfaceSpec;

struct SurfaceResult {
  geom::SourceSpec source;              ///< the source the map was built from (never automatic)
  std::optional<SourceChoice> choice;   ///< set when the recipe says `source = auto`
  std::vector<geom::DartRecord> darts;  ///< every dart cut (explicit and automatic)
  wcode::KnitMap map;
  wcode::WeavingMap weaving;            ///< built from the stitch mesh (pass `weaving`); the W-code weaves this
  std::vector<WarpResult> warps;
  std::string lengths_png;              ///< `<piece>.lengths.png`: surface vs woven length per warp
  std::vector<PassTiming> timings;
  std::map<std::string, double> stats;  ///< e.g. stitch width/height mean/min/max, faces, vertices
  std::vector<diag::Diagnostic> warnings;
  KnittedMesh stitch_mesh;  ///< the stitch mesh as knitted (pass "stitches"), for the piece's page
  std::vector<double> row_weft_mm;  ///< per knitting row: its weft's length on the surface (pass "stitches")
  std::vector<wcode::RowTurns> row_turns;  ///< per weaving row: the warps its weft turns at (pass "weaving")
};

/// Runs the geometry passes in order (surface -> checks -> remesh -> source cut ->
/// field -> darts -> isocurves -> stitch mesh -> knitting map). Throws
/// diag::UserError with a located diagnostic for bad input. `fit`, when given, sees the
/// isocurves before the passes that follow them (the compile pipeline checks there that
/// the warps fit the machine) and may throw. With `source = auto` it screens the candidates
/// (pass `choose_source`, geom::screen_sources, against job.source.bounds), finishes at most two
/// (the best, then the axis plane near it, the mirror plane, an unseparated runner-up) with this whole pipeline, `fit` included (pass `finish_candidates`; a candidate `fit`
/// refuses does not fit), keeps the best by the exact score, fills `choice` and adds a note
/// naming the chosen source.
SurfaceResult compile_surface(const SurfaceJob& job, const std::function<void(const geom::WarpCurves&)>& fit = {});

/// The exact score of source `spec` on a prepared surface: the whole pipeline runs (job's debug
/// and dump options ignored); a bad-input error makes it `fits = false` with the message in why_not.
geom::SourceScore exact_score(const SurfaceJob& job, const geom::PreparedSurface& prepared, const geom::SourceSpec& spec,
                              const std::optional<geom::MirrorPlane>& mirror);

/// The passes after the isocurves, on given warps (left to right, each running bottom to
/// top): samples -> strips -> knitmap -> weaving -> lengths -> stitches. `timings` (the geometry
/// passes' so far) is continued. Each pass is timed; `job.dump_after` names a pass whose
/// result is written to job.debug_dir (geom::PassRunner; nothing without one): samples -> <piece>.samples.obj,
/// strips -> <piece>.strips.ply, knitmap -> <piece>.knit, weaving -> <piece>.weaving.png,
/// lengths -> <piece>.lengths.csv,
/// stitches -> <piece>.stitches.ply (written whenever debug_dir is set).
/// result.map always keeps the knitting-map rules (checked). stats holds the stitch
/// statistics (see stitch_output.hpp) plus warps, columns, map_rows, worst_warp_error_mm,
/// worst_warp_error_stitches, worst_warp, warps_within_one_stitch, warps_20mm,
/// warps_20mm_within_one_stitch, worst_column_excess, worst_column, gap_floats (warp gaps bridged
/// by floats), gap_float_releases, gap_floats_short (warps whose floats are more than one s_h
/// shorter than their gaps: fewer rows between the lips than the gap needs). `warps` and the stats count what `weaving` weaves (wcode::woven_stitches),
/// floats included.
SurfaceResult compile_warps(const SurfaceJob& job, std::vector<WarpPolyline> warps,
                            std::vector<PassTiming> timings = {});

}  // namespace weave::compiler
