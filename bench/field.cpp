// The geodesic field alone, in process: `weave_bench_field [--reps N]` prints, per Table 1 recipe,
// the median over N runs of the field passes' times (warp_curves' own pass timings: source,
// field, auto_darts, isocurves), of the whole warp_curves call and of its CPU time (all threads). For A/B work on the march,
// where the CLI's wall time is too noisy on a shared machine.
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/shape.hpp"

#include "weave/geom/warp_curves.hpp"

using namespace weave::geom;

namespace {

namespace fs = std::filesystem;

// The surface pieces of examples/table1, in file name order: each recipe's own job (surface,
// scale, source, darts, stitch) as `weave compile` builds it.
std::vector<std::pair<std::string, SurfaceJob>> table1_jobs() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(WEAVE_SOURCE_ROOT) / "examples" / "table1"))
    if (e.path().extension() == ".weave") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, SurfaceJob>> out;
  for (const auto& f : files) {
    const weave::lang::Recipe recipe = weave::lang::load_recipe(f.string());
    for (const auto& piece : recipe.pieces)
      if (piece.surface) out.emplace_back(f.stem().string(), weave::pipeline::surface_job(piece));
  }
  return out;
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
  std::vector<std::pair<std::string, SurfaceJob>> rows;
  try {
    rows = table1_jobs();
  } catch (const weave::diag::UserError& e) {
    std::fprintf(stderr, "weave_bench_field: %s\n", e.what());
    return 1;
  }
  fmt::print("| recipe | faces | source (ms) | field (ms) | auto_darts (ms) | isocurves (ms) | warp_curves (ms) | its CPU time (ms) |\n");
  fmt::print("|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, job] : rows) {
    std::map<std::string, std::vector<double>> t;
    long faces = 0;
    for (int k = 0; k < reps; ++k) {
      const double c0 = cpu_ms();
      const WarpCurves w = warp_curves(job);
      t["cpu"].push_back(cpu_ms() - c0);
      faces = w.F.rows();
      double total = 0;
      for (const auto& p : w.timings) {
        t[p.pass].push_back(p.ms);
        total += p.ms;
      }
      t["total"].push_back(total);
    }
    fmt::print("| {} | {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} |\n", name, faces, median(t["source"]),
               median(t["field"]), median(t["auto_darts"]), median(t["isocurves"]), median(t["total"]), median(t["cpu"]));
    std::fflush(stdout);
  }
  return 0;
}
