// Test input: warp isocurves of surfaces whose geodesic field is known in closed form.
#pragma once

#include <cmath>
#include <vector>

#include "weave/compiler/sample_warps.hpp"

namespace weave::test {

using compiler::WarpPolyline;
constexpr double kPi = 3.14159265358979323846;

/// Spherical cap of radius R (mm) and polar half-angle alpha (rad; pi/2 = hemisphere), dome
/// towards +z, source plane x = x0 (|x0| < R sin alpha). The isocurve at distance d is the arc
/// of the circle x = R sin(d / R + asin(x0 / R)) above z = R cos alpha, run from y < 0 to y > 0
/// (so (g x t) . n > 0). Warps at d = k s_w for every integer k with an arc longer than min_len.
inline std::vector<WarpPolyline> cap_warps(double R, double alpha, double s_w, double x0 = 0.0,
                                           double step = 0.25, double min_len = 0.2) {
  std::vector<WarpPolyline> out;
  const double phi0 = std::asin(x0 / R);
  const int kmax = static_cast<int>(std::ceil(R * kPi / s_w)) + 1;
  for (int k = -kmax; k <= kmax; ++k) {
    const double d = k * s_w;
    const double phi = d / R + phi0;  // latitude of the circle measured from the plane x = 0
    if (std::abs(phi) >= kPi / 2) continue;
    const double x = R * std::sin(phi), r0 = R * std::cos(phi);
    const double zmin = R * std::cos(alpha);
    if (r0 <= zmin) continue;
    const double t0 = std::asin(std::min(1.0, zmin / r0));
    const double len = r0 * (kPi - 2 * t0);
    if (len < min_len) continue;
    const int n = std::max(2, static_cast<int>(std::ceil(len / step)));
    WarpPolyline w;
    w.distance_mm = d;
    for (int i = 0; i <= n; ++i) {
      const double t = t0 + (kPi - 2 * t0) * i / n;
      w.points.emplace_back(x, -r0 * std::cos(t), r0 * std::sin(t));
    }
    out.push_back(std::move(w));
  }
  return out;
}

inline double cap_warp_length(double R, double alpha, double d, double x0 = 0.0) {
  const double phi = d / R + std::asin(x0 / R), r0 = R * std::cos(phi), zmin = R * std::cos(alpha);
  return r0 * (kPi - 2 * std::asin(std::min(1.0, zmin / r0)));
}

/// Flat plate in the xy plane, warps x = k s_w for k = 0..floor(W / s_w), running y from
/// bottom(x) to top(x) (functions of x, mm). Normal +z.
template <class Bottom, class Top>
std::vector<WarpPolyline> plate_warps(double W, double s_w, Bottom bottom, Top top, double step = 0.25) {
  std::vector<WarpPolyline> out;
  for (int k = 0; k * s_w <= W + 1e-9; ++k) {
    const double x = k * s_w, y0 = bottom(x), y1 = top(x);
    const int n = std::max(2, static_cast<int>(std::ceil((y1 - y0) / step)));
    WarpPolyline w;
    w.distance_mm = x;
    for (int i = 0; i <= n; ++i) w.points.emplace_back(x, y0 + (y1 - y0) * i / n, 0.0);
    out.push_back(std::move(w));
  }
  return out;
}

/// Cylinder of radius r about the y axis, source along the ruling phi = 0: the warps are the
/// rulings phi = k s_w / r, |phi| <= angle / 2, y in [0, length].
inline std::vector<WarpPolyline> cylinder_warps(double r, double angle, double length, double s_w) {
  std::vector<WarpPolyline> out;
  const int kmax = static_cast<int>(std::floor(angle / 2 * r / s_w));
  for (int k = -kmax; k <= kmax; ++k) {
    const double phi = k * s_w / r;
    WarpPolyline w;
    w.distance_mm = k * s_w;
    w.points = {{r * std::sin(phi), 0.0, r * std::cos(phi)}, {r * std::sin(phi), length, r * std::cos(phi)}};
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace weave::test
