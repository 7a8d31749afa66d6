// The geodesic field alone, in process: `weave_bench_field [--reps N]` prints, per Table 1 surface,
// the median over N runs of the field passes' times (warp_curves' own pass timings: source,
// field, auto_darts, isocurves), of the whole warp_curves call and of its CPU time (all threads). For A/B work on the march,
// where the CLI's wall time is too noisy on a shared machine.
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "weave/geom/warp_curves.hpp"

using namespace weave::geom;

namespace {

struct Row {
  std::string name;
  SurfaceJob job;
};

SurfaceJob plane_job(double sw, double sh) {
  SurfaceJob job;
  job.piece = "bench";
  job.source.kind = SourceKind::plane;
  job.source.normal = {1, 0, 0};
  job.source.point = {0, 0, 0};
  job.stitch_width_mm = sw;
  job.stitch_height_mm = sh;
  return job;
}

Row mesh_row(const std::string& name, const std::string& file, double scale, double sh, bool darts) {
  Row r{name, plane_job(2.0, sh)};
  r.job.surface.kind = SurfaceKind::mesh_file;
  r.job.surface.path = std::string(WEAVE_SOURCE_ROOT) + "/examples/meshes/" + file;
  r.job.surface.mm_per_unit = scale;
  r.job.auto_darts = darts;
  return r;
}

Row hemisphere_row(const std::string& name, double radius, double sh) {
  Row r{name, plane_job(2.0, sh)};
  r.job.surface.kind = SurfaceKind::hemisphere;
  r.job.surface.params = {{"radius", radius}};
  r.job.source.point = {1, 0, 0};
  return r;
}

// CPU time of every thread of the process so far, ms (steadier than wall time on a loaded machine).
double cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec / 1e3; };
  return ms(u.ru_utime) + ms(u.ru_stime);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 9;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--reps" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
  // The stitches of examples/table1 (the hemispheres' radii and the vests' scales as there).
  const std::vector<Row> rows = {hemisphere_row("Hemisphere", 46, 1.05), hemisphere_row("Hemisphere x2", 92, 1.05),
                                 mesh_row("Vest-Front", "mannequin_front.obj", 6.5, 1.16, false),
                                 mesh_row("Vest-Back", "mannequin_back.obj", 6.5, 1.15, false),
                                 mesh_row("Triple-Peak", "triple_peak.obj", 6.5, 1.21, true)};
  fmt::print("| surface | faces | source (ms) | field (ms) | auto_darts (ms) | isocurves (ms) | warp_curves (ms) | its CPU time (ms) |\n");
  fmt::print("|---|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    std::map<std::string, std::vector<double>> t;
    long faces = 0;
    for (int k = 0; k < reps; ++k) {
      const double c0 = cpu_ms();
      const WarpCurves w = warp_curves(row.job);
      t["cpu"].push_back(cpu_ms() - c0);
      faces = w.F.rows();
      double total = 0;
      for (const auto& p : w.timings) {
        t[p.pass].push_back(p.ms);
        total += p.ms;
      }
      t["total"].push_back(total);
    }
    fmt::print("| {} | {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} |\n", row.name, faces, median(t["source"]),
               median(t["field"]), median(t["auto_darts"]), median(t["isocurves"]), median(t["total"]), median(t["cpu"]));
    std::fflush(stdout);
  }
  return 0;
}
