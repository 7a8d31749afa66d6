// Measurement tool (not a test): geodesic field error and warp lengths on analytic surfaces and shared meshes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/core.h>

#include "weave/geom/warp_curves.hpp"
#include "weave/geom/isocurves.hpp"

using namespace weave::geom;

int main(int argc, char** argv) {
  std::string what = argc > 1 ? argv[1] : "hemisphere";
  double R = argc > 2 ? std::stod(argv[2]) : 50;
  double sw = argc > 3 ? std::stod(argv[3]) : 2, sh = argc > 4 ? std::stod(argv[4]) : 1;
  SurfaceJob job;
  job.surface.kind = SurfaceKind::hemisphere;
  job.surface.params = {{"radius", R}};
  job.source.normal = {1, 0, 0};
  job.stitch_width_mm = sw;
  job.stitch_height_mm = sh;
  job.max_warps = 100000;
  auto t0 = std::chrono::steady_clock::now();
  WarpCurves w = warp_curves(job);
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  double se = 0, mx = 0;
  int n = 0;
  for (int v = 0; v < w.V.rows(); ++v) {
    double ex = R * std::asin(std::clamp(std::abs(w.V(v, 0)) / R, 0.0, 1.0));
    if (ex < 1e-9) continue;
    double e = std::abs(std::abs(w.D[v]) - ex) / ex;
    se += e, mx = std::max(mx, e), ++n;
  }
  fmt::print("{}: V {} F {} time {:.1f} ms, field mean rel err {:.4f}% max {:.3f}%\n", what, w.V.rows(), w.F.rows(), ms, 100 * se / n, 100 * mx);
  for (auto& t : w.timings) fmt::print("  {} {:.1f} ms\n", t.pass, t.ms);
  Eigen::VectorXd DA(w.V.rows());
  for (int v = 0; v < w.V.rows(); ++v) DA[v] = (w.V(v,0) < 0 ? -1 : 1) * R * std::asin(std::clamp(std::abs(w.V(v, 0)) / R, 0.0, 1.0));
  Mesh mm{w.V, w.F};
  auto ca = isocurves(mm, DA, sw, {});
  for (std::size_t i = 0; i < ca.size(); ++i) {
    auto& c = ca[i];
    double ex = M_PI * R * std::cos(c.distance_mm / R);
    fmt::print("analytic-field k {:4d} len {:9.3f} exact {:9.3f} err {:+.3f}% | fmm {:+.3f}%\n", c.k, c.length_mm, ex, 100 * (c.length_mm - ex) / ex, 100*(w.curves[i].length_mm-ex)/ex);
  }
  for (auto& c : w.curves) {
    double ex = M_PI * R * std::cos(c.distance_mm / R);
    fmt::print("k {:4d} d {:8.2f} len {:9.3f} exact {:9.3f} err {:+.3f}% pts {}\n", c.k, c.distance_mm, c.length_mm, ex, 100 * (c.length_mm - ex) / ex, c.points.size());
  }
}
