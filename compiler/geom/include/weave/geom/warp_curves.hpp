// The geometry stage's output for the stitch-mesh stage: warp isocurves, the cut mesh and its field.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "weave/geom/job.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/geom/cut_dart.hpp"
#include "weave/geom/mesh.hpp"

namespace weave::geom {

/// One warp thread's isocurve: the level set D = k * s_w of the signed geodesic distance.
///
/// ORIENTATION CONTRACT: `points` run so that, with n the surface normal and g the distance
/// gradient of the face a segment lies in, every segment's tangent t = p[i+1] - p[i] satisfies
/// (g x t) . n > 0. Equivalently t points along n x g: looking at the surface from its normal
/// side with distance increasing to the right, every curve runs "up". So all curves start on the
/// same side of the piece (the "bottom", where weaving starts) and end on the other.
///
/// PIECES: where the outline is concave (a vest's armhole) a level set can leave the surface
/// and come back: the warp then has several pieces, one after the other along the curve
/// direction, and floats over the gaps. piece_begin[i] is the index in `points` of piece i's
/// first point (piece_begin[0] == 0; piece i ends just before piece_begin[i+1]); the segment
/// between two pieces is NOT on the surface. Every piece starts and ends on the boundary.
/// Pieces that fold back over each other are refused by the isocurves pass.
struct Isocurve {
  int k = 0;                             ///< level index: distance_mm = k * s_w
  double distance_mm = 0;                ///< signed geodesic distance of the level
  std::vector<Eigen::Vector3d> points;   ///< ordered polyline(s), mm, bottom to top
  double length_mm = 0;                  ///< woven length: sum of the pieces' lengths (gaps excluded), mm
  std::vector<int> piece_begin{0};       ///< first point of each piece; size 1 for one piece
};

/// Everything the geometry passes produce for one piece.
struct WarpCurves {
  std::vector<DartRecord> darts; ///< every dart cut, explicit ones first
  std::vector<Isocurve> curves;  ///< sorted by distance: left to right, warp 1 first
  Eigen::MatrixXd V;             ///< #V x 3 final (remeshed, source-cut, darted) mesh, mm
  Eigen::MatrixXi F;             ///< #F x 3 its triangles, counter-clockwise around the normal
  Eigen::VectorXd D;             ///< #V signed geodesic distance, mm
  std::vector<PassTiming> timings;
  std::vector<diag::Diagnostic> warnings;
};

/// Runs the geometry passes in order, timing each: load_surface, check_surface, remesh (when
/// edges are long against min(s_w, s_h)), cut_source, geodesic_distance, darts (explicit, then
/// automatic while interior extrema remain when job.auto_darts), isocurves. Writes the debug
/// files (field PLY, isocurves OBJ) to job.debug_dir when set.
/// Throws diag::UserError with a located diagnostic for bad input (mesh, source, topology,
/// interior extrema without darts, closed or broken isocurves). Whether the warps fit a machine
/// is not checked here: that is the compile pipeline's "fit to the machine" stage.
WarpCurves warp_curves(const SurfaceJob& job);

/// The passes before the source: the loaded, checked, remeshed surface with its explicit darts.
struct PreparedSurface {
  Mesh mesh;
  std::vector<DartRecord> darts;
  std::vector<PassTiming> timings;
  std::vector<diag::Diagnostic> warnings;
};

/// load_surface, check_surface, remesh, darts (explicit): the part of warp_curves that does not
/// depend on the source, so that `source = auto` runs it once for every candidate.
PreparedSurface prepare_surface(const SurfaceJob& job);

/// prepare_surface, with `beside_check(mesh)` run on the other core while the surface is checked
/// when the mesh checked is the one prepared (no remesh, no explicit darts; it is then
/// PreparedSurface::mesh), and not at all otherwise: `source = auto`'s screening mesh, which
/// does not depend on the source. Its adjacency (detail::shared_topology) is built first, so
/// that the check and the task read one. A bad surface is the check's error, raised once the
/// task has returned, whatever the task throws (both always run; the task's error is raised only
/// when the surface is good); the task must not throw diag::UserError.
PreparedSurface prepare_surface(const SurfaceJob& job, const std::function<void(const Mesh&)>& beside_check);

/// The passes from cut_source on, on a prepared surface (job.source must not be automatic).
WarpCurves warp_curves(const SurfaceJob& job, const PreparedSurface& prepared);

}  // namespace weave::geom
