// Pass "auto_darts": cut darts from the geodesic field's interior extrema to the boundary (`darts = auto`).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "weave/diag/diagnostics.hpp"
#include "weave/geom/cut_dart.hpp"
#include "weave/geom/cut_source.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/job.hpp"
#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// While the signed field (interior_extrema of field.values(), tolerance 2 % of
/// job.stitch_width_mm) has interior extrema: with job.auto_darts, cut a dart from each along the
/// shortest edge path to the boundary on its side of the source, carry `src.side` to the new
/// vertices and recompute the field, at most 16 rounds; without it, throw. The extrema of a field
/// whose h/4 level is pending are found on its h/2 estimate (the same extremum vertices, measured on
/// the Table 1 meshes: the level only refines the values); the field is finished before the
/// round that finds none, so the answer is always the final field's. On return `field` is
/// complete. Each dart is noted in `notes` and recorded in `cut`. Throws diag::UserError at
/// job.surface.where: extrema without darts = auto, extrema left after 16 rounds, or no path to
/// the boundary. Returns whether a dart was cut.
bool cut_auto_darts(Mesh& m, SourceCut& src, GeodesicField& field, const SurfaceJob& job,
                    std::vector<diag::Diagnostic>& notes, std::vector<DartRecord>& cut);

}  // namespace weave::geom
