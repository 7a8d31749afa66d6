// Measurement tool (not a test): geodesic error and time against exact geodesics, for docs/geometry.md.
//   geom_measure mesh FILE MM_PER_UNIT [auto] [exact]   the plane x = 0 source on a mesh file
//   geom_measure KIND P1 [P2 [P3]] [exact]              a parametric surface (hemisphere R, cap R A, ...)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "weave/geom/exact_geodesic_distance.hpp"
#include "weave/geom/geodesic_distance.hpp"
#include "weave/geom/isocurves.hpp"
#include "weave/geom/warp_curves.hpp"

using namespace weave::geom;

namespace {
double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) try {
  if (argc < 3) {
    std::fprintf(stderr, "usage: geom_measure mesh FILE MM_PER_UNIT [auto] [exact] | KIND P... [exact]\n");
    return 2;
  }
  SurfaceJob job;
  job.piece = "measure";
  job.source.normal = {1, 0, 0};
  job.stitch_width_mm = 2;
  job.stitch_height_mm = 1;
  if (const char* dir = std::getenv("WEAVE_DEBUG_DIR")) job.debug_dir = dir, job.dump_after = "darts";
  bool exact = false;
  std::string kind = argv[1];
  std::vector<double> nums;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "auto")) job.auto_darts = true;
    else if (!std::strcmp(argv[i], "exact")) exact = true;
    else if (kind == "mesh" && job.surface.path.empty()) job.surface.path = argv[i];
    else nums.push_back(std::stod(argv[i]));
  }
  if (kind == "mesh") {
    job.surface.kind = SurfaceKind::mesh_file;
    job.surface.mm_per_unit = nums.at(0);
  } else {
    const weave::lang::SurfaceInfo* info = weave::lang::find_surface(kind);  // the one surface catalogue
    if (!info) throw std::runtime_error("unknown surface " + kind);
    job.surface.kind = info->kind;
    for (std::size_t i = 0; i < info->params.size() && i < nums.size(); ++i)
      job.surface.params[std::string(info->params[i].name)] = nums[i];
  }
  double t0 = now_ms();
  WarpCurves w = warp_curves(job);
  double total = now_ms() - t0;
  fmt::print("{} {}: V {} F {}, {} warps (k {}..{}), total {:.0f} ms:", kind, job.surface.path, w.V.rows(), w.F.rows(),
             w.curves.size(), w.curves.front().k, w.curves.back().k, total);
  for (auto& t : w.timings) fmt::print(" {} {:.0f}", t.pass, t.ms);
  // A digest of the final field, to compare two builds' fields bit for bit.
  double sum = 0, sum2 = 0;
  for (int v = 0; v < w.D.size(); ++v) sum += w.D[v], sum2 += w.D[v] * w.D[v] * (v % 7 + 1);
  fmt::print(", field digest {:.17g} {:.17g}\n", sum, sum2);
  for (auto& d : w.warnings) fmt::print("  {}", weave::diag::format(d));
  if (!exact) return 0;
  Mesh m{w.V, w.F};
  std::vector<int> src;
  for (int v = 0; v < m.vertices(); ++v)
    if (w.D[v] == 0) src.push_back(v);
  t0 = now_ms();
  Eigen::VectorXd fm = fast_marching(m, src);
  double t_fm = now_ms() - t0;
  t0 = now_ms();
  Eigen::VectorXd gd = geodesic_distance(m, src);
  double t_gd = now_ms() - t0;
  t0 = now_ms();
  Eigen::VectorXd ex = exact_geodesic_distance(m, src);
  double t_ex = now_ms() - t0;
  auto err = [&](const Eigen::VectorXd& D) {
    double s = 0, mx = 0;
    int n = 0;
    for (int v = 0; v < m.vertices(); ++v) {
      if (ex[v] < 2.0) continue;  // relative error is meaningless at the source
      double e = std::abs(D[v] - ex[v]) / ex[v];
      s += e, mx = std::max(mx, e), ++n;
    }
    return std::pair{s / n, mx};
  };
  auto [fm_mean, fm_max] = err(fm);
  auto [gd_mean, gd_max] = err(gd);
  auto [pipe_mean, pipe_max] = err(w.D.cwiseAbs());  // the pipeline's field (signed: sides marched apart)
  // Warp lengths from the exact field on the same mesh.
  Eigen::VectorXd exs = ex;
  for (int v = 0; v < m.vertices(); ++v) exs[v] *= w.D[v] < 0 ? -1 : 1;
  auto ce = isocurves(m, exs, job.stitch_width_mm, {}, nullptr, true);
  double worst = 0, worst_any = 0;
  int compared = 0;
  for (const auto& c : w.curves)
    for (const auto& e : ce)
      if (e.k == c.k) {
        double r = std::abs(c.length_mm - e.length_mm) / e.length_mm;
        worst_any = std::max(worst_any, r);
        if (e.length_mm >= 20) worst = std::max(worst, r), ++compared;
      }
  fmt::print("  exact {:.0f} ms ({} warps) | fast marching {:.0f} ms: mean {:.3f}% max {:.2f}% | field (Richardson) {:.0f} ms: "
             "mean {:.4f}% max {:.3f}% | pipeline field mean {:.4f}% max {:.3f}% | warp length vs exact: worst {:.3f}% "
             "over {} warps >= 20 mm, {:.2f}% over all\n",
             t_ex, ce.size(), t_fm, 100 * fm_mean, 100 * fm_max, t_gd, 100 * gd_mean, 100 * gd_max, 100 * pipe_mean,
             100 * pipe_max, 100 * worst, compared, 100 * worst_any);
  return 0;
} catch (const weave::diag::UserError& e) {
  std::fprintf(stderr, "%s", e.diagnostics().str().c_str());
  return 1;
}
