// Pass "samples": each warp isocurve resampled into equal arc-length segments of about s_h.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace weave::compiler {

/// One warp isocurve as the geometry passes hand it over (geom::Isocurve): polyline
/// pieces in mm running from the piece's bottom side to its top side. Where the outline is
/// concave the level set leaves the surface: the warp then has several pieces, one after
/// the other, piece i starting at points[piece_begin[i]]; the gaps between them are not
/// on the surface (the warp floats there).
struct WarpPolyline {
  double distance_mm = 0;                 ///< signed geodesic distance of the isocurve
  std::vector<Eigen::Vector3d> points;    ///< >= 2 points per piece, mm
  std::vector<int> piece_begin{0};        ///< first point of each piece
};

/// A warp sampled for linking: points[0..n], n = segments() even and >= 2. Each piece
/// is sampled at equal arc length; two pieces are joined by a gap of two segments (via
/// the gap chord's midpoint) marked in `gap`, so that coarse steps (segment pairs) still
/// tile the warp and never straddle a piece's end.
struct SampledWarp {
  double distance_mm = 0;
  double length_mm = 0;                   ///< arc length of the pieces (gaps excluded), mm
  std::vector<Eigen::Vector3d> points;    ///< n + 1 samples, mm
  std::vector<char> gap;                  ///< per segment: 1 when it bridges two pieces (off the surface)
  int segments() const { return static_cast<int>(points.size()) - 1; }
};

/// Resamples every piece by arc length into an even number of segments (at least 2), so that
/// segment pairs ("coarse steps" of about 2 s_h, the linking pass's unit) tile each piece
/// exactly. A warp of total length L gets round(L / (2 s_h)) pairs (at least one per piece),
/// shared among its pieces by least squared error of the segments against s_h (largest
/// remainder where that is as good): |n - L / s_h| <= 1 for the whole warp (n its segments on
/// the surface), not only per piece.
///
/// In:  polylines left to right (increasing distance), each piece with >= 2 points; s_h > 0.
/// Out: one SampledWarp per polyline, same order.
/// Postconditions (checked): even segment counts; gaps only as whole coarse steps between
/// pieces; first/last samples are the polyline's ends. Samples are equally spaced in arc
/// length along each piece (tested).
/// Complexity: O(total input points + total samples).
std::vector<SampledWarp> sample_warps(const std::vector<WarpPolyline>& polylines, double s_h);

}  // namespace weave::compiler
