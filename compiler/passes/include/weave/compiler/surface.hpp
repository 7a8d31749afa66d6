// The surface pipeline's contract: a geom::SurfaceJob in, a knitting map with its warp list out.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "weave/geom/job.hpp"
#include "weave/lang/diagnostics.hpp"
#include "weave/wcode/knit_map.hpp"

namespace weave::compiler {

using geom::DartSpec;
using geom::PassTiming;
using geom::Point3;
using geom::SourceKind;
using geom::SourceSpec;
using geom::SurfaceJob;
using geom::SurfaceKind;
using geom::SurfaceSpec;

/// One warp thread = one isocurve, numbered left to right by increasing signed distance.
struct WarpResult {
  int index = 0;               ///< 1-based
  double distance_mm = 0;      ///< signed geodesic distance of its isocurve
  double length_mm = 0;        ///< demanded woven length (isocurve length)
  double mapped_length_mm = 0; ///< released stitches x s_h in the map
  int stitches = 0;            ///< released stitches (C bits set) for this warp
};

struct SurfaceResult {
  wcode::KnitMap map;
  std::vector<WarpResult> warps;
  std::vector<PassTiming> timings;
  std::map<std::string, double> stats;  ///< e.g. stitch width/height mean/min/max, faces, vertices
  std::vector<lang::Diagnostic> warnings;
};

/// Runs the geometry passes in order (surface -> checks -> remesh -> source cut ->
/// field -> darts -> isocurves -> stitch mesh -> knitting map). Throws
/// lang::UserError with a located diagnostic for bad input.
SurfaceResult compile_surface(const SurfaceJob& job);

}  // namespace weave::compiler
