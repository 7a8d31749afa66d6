// Arc-length resampling of warp isocurves (pass "samples").
#include "weave/compiler/sample_warps.hpp"

#include <cmath>
#include <string>

#include "weave/lang/diagnostics.hpp"

namespace weave::compiler {
namespace {

/// Samples `count + 1` points at equal arc length along `pts` (cumulative lengths `cum`).
std::vector<Eigen::Vector3d> resample(const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& cum,
                                      int count) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(count) + 1);
  const double total = cum.back();
  out.push_back(pts.front());
  std::size_t seg = 0;  // current input segment [seg, seg+1]
  for (int i = 1; i < count; ++i) {
    const double s = total * static_cast<double>(i) / static_cast<double>(count);
    while (seg + 2 < cum.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? (s - cum[seg]) / len : 0.0;
    out.push_back(pts[seg] + std::clamp(t, 0.0, 1.0) * (pts[seg + 1] - pts[seg]));
  }
  out.push_back(pts.back());
  return out;
}

}  // namespace

std::vector<SampledWarp> sample_warps(const std::vector<WarpPolyline>& polylines, double s_h) {
  WEAVE_ASSERT(s_h > 0, "stitch height must be positive");
  std::vector<SampledWarp> out;
  out.reserve(polylines.size());
  std::vector<double> cum;
  for (std::size_t w = 0; w < polylines.size(); ++w) {
    const auto& pts = polylines[w].points;
    WEAVE_ASSERT(pts.size() >= 2, "warp " + std::to_string(w + 1) + " has fewer than two points");
    cum.assign(pts.size(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
    const double length = cum.back();
    int pairs = static_cast<int>(std::lround(length / (2.0 * s_h)));
    if (pairs < 1) pairs = 1;
    SampledWarp sw;
    sw.distance_mm = polylines[w].distance_mm;
    sw.length_mm = length;
    sw.points = resample(pts, cum, 2 * pairs);
    WEAVE_ASSERT(sw.segments() == 2 * pairs && sw.segments() >= 2, "sampling produced an odd segment count");
    out.push_back(std::move(sw));
  }
  return out;
}

}  // namespace weave::compiler
