// Pass "samples": each warp isocurve resampled into equal arc-length segments of about s_h.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace weave::compiler {

/// One warp isocurve as the geometry passes hand it over: an open polyline in mm
/// whose points run from the piece's bottom side to its top side.
struct WarpPolyline {
  double distance_mm = 0;                 ///< signed geodesic distance of the isocurve
  std::vector<Eigen::Vector3d> points;    ///< >= 2 points, mm
};

/// A warp sampled for linking: points[0..n], n = segments() even and >= 2, all
/// segments of equal arc length length_mm / n (the polyline's own length).
struct SampledWarp {
  double distance_mm = 0;
  double length_mm = 0;                   ///< arc length of the input polyline, mm
  std::vector<Eigen::Vector3d> points;    ///< n + 1 points on the polyline, mm
  int segments() const { return static_cast<int>(points.size()) - 1; }
};

/// Resamples every polyline by arc length into n = 2 * round(L / (2 s_h)) segments
/// (at least 2), so that segment pairs ("coarse steps" of 2 s_h, the linking pass's
/// unit) tile each warp exactly. The fine spacing L / n is within s_h * (1 +- 1/n')
/// of s_h; |n - L / s_h| <= 1.
///
/// In:  polylines left to right (increasing distance), each with >= 2 points; s_h > 0.
/// Out: one SampledWarp per polyline, same order.
/// Postconditions (checked): even segment counts >= 2; first/last samples are the
/// polyline's ends. Samples are equally spaced in arc length (tested).
/// Complexity: O(total input points + total samples).
std::vector<SampledWarp> sample_warps(const std::vector<WarpPolyline>& polylines, double s_h);

}  // namespace weave::compiler
