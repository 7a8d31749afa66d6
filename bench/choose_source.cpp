// `source = auto` benchmark: on the paper's meshes, the automatic choice against the paper's
// plane (score, time), in rotated frames (angle to the paper's symmetry plane), and against an
// exhaustive sweep of planes through the centroid at 5-degree steps. Prints a Markdown section
// for bench/results.md; exits 1 when a "done when" of issue 16 fails.
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "weave/compiler/surface.hpp"
#include "weave/geom/choose_source.hpp"
#include "weave/geom/warp_curves.hpp"
#include "turned_obj.hpp"  // tests/support

namespace fs = std::filesystem;
using namespace weave;
using Clock = std::chrono::steady_clock;

namespace {

struct Model {
  std::string name, mesh;
  double s_h;
  bool darts;
};

const std::vector<Model> kModels = {
    {"Vest-Front", "mannequin_front.obj", 1.15, false},
    {"Vest-Back", "mannequin_back.obj", 1.15, false},
    {"Triple-Peak", "triple_peak.obj", 1.24, true},
};

geom::SurfaceJob job_for(const Model& m, const std::string& path) {
  geom::SurfaceJob job;
  job.piece = "bench";
  job.surface.kind = geom::SurfaceKind::mesh_file;
  job.surface.path = path;
  job.surface.mm_per_unit = 6.5;
  job.source.kind = geom::SourceKind::plane;
  job.source.normal = {1, 0, 0};
  job.source.point = {0, 0, 0};
  job.auto_darts = m.darts;
  job.stitch_width_mm = 2.0;
  job.stitch_height_mm = m.s_h;
  job.source.bounds.warps = 100;
  return job;
}

double ms(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median_ms(const std::function<void()>& fn, int n = 3) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    fn();
    t.push_back(ms(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

Eigen::Vector3d vec(const geom::Point3& p) { return {p[0], p[1], p[2]}; }

/// Angle (degrees) between two planes' normals, n and -n alike.
double plane_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / std::numbers::pi;
}

std::string describe(const geom::SourceScore& s) {
  if (!s.fits) return "does not fit: " + s.why_not.substr(0, 60);
  return fmt::format("{:.3f} ({} warps, {} darts, distortion {:.3f}, {} splits, {:.0f} turns, asym {:.2f})", s.total,
                     s.warps, s.darts, s.distortion, s.splits, s.short_rows, s.asymmetry);
}

}  // namespace

/// `--choices`: each row's choice, its finalists (exact) and the screening's best (no timing).
void print_choices(const compiler::SurfaceResult& r, const std::string& row) {
  const compiler::SourceChoice& c = *r.choice;
  fmt::print("{}: {} finished {}\n", row, c.recipe, c.finished);
  auto rank = [&](const geom::SourceCandidate& x) {
    for (std::size_t i = 0; i < c.screened.size(); ++i)
      if (geom::recipe_text(c.screened[i].spec) == geom::recipe_text(x.spec)) return std::pair{static_cast<int>(i) + 1, c.screened[i].score.total};
    return std::pair{0, 0.0};
  };
  for (const auto& b : c.best) {
    const auto [k, t] = rank(b);
    fmt::print("  {} {} exact={} total {:.4f} darts {} | screened rank {} total {:.4f}\n", b.family, geom::recipe_text(b.spec), b.score.exact,
               b.score.total, b.score.darts, k, t);
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(30, c.screened.size()); ++i) {
    const auto& x = c.screened[i];
    fmt::print("    #{} {} {} fits={} total {:.4f} warps {} darts {} dist {:.4f} splits {} turns {:.1f} asym {:.4f}\n", i + 1, x.family,
               geom::recipe_text(x.spec), x.score.fits, x.score.total, x.score.warps, x.score.darts, x.score.distortion, x.score.splits,
               x.score.short_rows, x.score.asymmetry);
  }
}

int main(int argc, char** argv) {
  const fs::path root = WEAVE_SOURCE_ROOT;
  if (argc > 1 && std::string(argv[1]) == "--choices") {
    const fs::path tmp = fs::temp_directory_path() / ("weave_bench_rotated_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    for (const Model& m : kModels) {
      geom::SurfaceJob job = job_for(m, (root / "examples/meshes" / m.mesh).string());
      job.source.kind = geom::SourceKind::automatic;
      print_choices(compiler::compile_surface(job), m.name);
      if (m.darts) continue;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(1.3 * k + 0.4), std::cos(2.1 * k + 1.1), 0.7 + 0.2 * k).normalized();
        const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7 + 0.9 * k, axis).toRotationMatrix();
        geom::SurfaceJob t = job_for(m, test::turned_obj((root / "examples/meshes" / m.mesh).string(), R,
                                                          (tmp / fmt::format("{}_{}.obj", m.name, k)).string()));
        t.source.kind = geom::SourceKind::automatic;
        print_choices(compiler::compile_surface(t), fmt::format("{} turned {}", m.name, k));
      }
    }
    fs::remove_all(tmp);
    return 0;
  }
  const bool sweep = argc < 2 || std::string(argv[1]) != "--no-sweep";
  int failures = 0;
  fmt::print("## `source = auto` (issue 16)\n\n");
  fmt::print("Time: median of 5 compiles each, given and auto interleaved (`compile_surface`: the surface to the stitch mesh and knitting map, in process; the finalists of auto run on parallel threads).\n\n");
  fmt::print("| model | given source | auto chose | angle to paper's plane | given ms | auto ms | ratio | given score | auto score |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|\n");
  for (const Model& m : kModels) {
    const std::string path = (root / "examples/meshes" / m.mesh).string();
    geom::SurfaceJob given = job_for(m, path);
    geom::SurfaceJob autom = given;
    autom.source.kind = geom::SourceKind::automatic;
    compiler::SurfaceResult r;
    // Interleaved (given, auto, given, auto, ...) so that the shared machine's load falls on both alike.
    std::vector<double> tg, ta;
    for (int rep = 0; rep < 5; ++rep) {
      tg.push_back(median_ms([&] { compiler::compile_surface(given); }, 1));
      ta.push_back(median_ms([&] { r = compiler::compile_surface(autom); }, 1));
    }
    std::sort(tg.begin(), tg.end());
    std::sort(ta.begin(), ta.end());
    const double t_given = tg[2], t_auto = ta[2];
    const geom::PreparedSurface prep = geom::prepare_surface(given);
    const auto mirror = r.choice->mirror;
    const geom::SourceScore s_given = compiler::exact_score(given, prep, given.source, mirror);
    const geom::SourceScore& s_auto = r.choice->chosen.score;
    const double angle = r.source.kind == geom::SourceKind::plane ? plane_angle(vec(r.source.normal), {1, 0, 0}) : 90;

    fmt::print("| {} | `{}` | `{}` | {:.1f} deg | {:.0f} | {:.0f} | {:.2f} | {} | {} |\n", m.name,
               geom::recipe_text(given.source), r.choice->recipe, angle, t_given, t_auto, t_auto / t_given,
               describe(s_given), describe(s_auto));
    if (t_auto > 5 * t_given) ++failures, fmt::print("\nFAIL: {} auto takes {:.1f}x the given compile\n\n", m.name, t_auto / t_given);
    if (m.darts && s_auto.darts > s_given.darts)
      ++failures, fmt::print("\nFAIL: {} auto needs {} darts, the paper's plane {}\n\n", m.name, s_auto.darts, s_given.darts);
    if (!m.darts && (angle > 20 || s_auto.warps > 100))
      ++failures, fmt::print("\nFAIL: {} auto plane is {:.1f} deg from the paper's ({} warps)\n\n", m.name, angle, s_auto.warps);
  }

  fmt::print("\n### Rotated frames\n\nThe vest meshes turned by fixed pseudo-random rotations; the angle is between the chosen "
             "plane and the paper's plane x = 0 turned with the mesh.\n\n| model | rotation | auto chose | warps | angle |\n|---|---|---|---|---|\n");
  const fs::path tmp = fs::temp_directory_path() / ("weave_bench_rotated_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  for (const Model& m : kModels) {
    if (m.darts) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(1.3 * k + 0.4), std::cos(2.1 * k + 1.1), 0.7 + 0.2 * k).normalized();
      const double turn = 0.7 + 0.9 * k;  // radians
      const Eigen::Matrix3d R = Eigen::AngleAxisd(turn, axis).toRotationMatrix();
      const std::string path = test::turned_obj((root / "examples/meshes" / m.mesh).string(), R,
                                           (tmp / fmt::format("{}_{}.obj", m.name, k)).string());
      geom::SurfaceJob job = job_for(m, path);
      job.source.kind = geom::SourceKind::automatic;
      const compiler::SurfaceResult r = compiler::compile_surface(job);
      const Eigen::Vector3d paper = R * Eigen::Vector3d(1, 0, 0);
      const double angle = r.source.kind == geom::SourceKind::plane ? plane_angle(vec(r.source.normal), paper) : 90;
      fmt::print("| {} | {:.0f} deg about [{:.2f}, {:.2f}, {:.2f}] | `{}` | {} | {:.1f} deg |\n", m.name, turn * 180 / std::numbers::pi,
                 axis.x(), axis.y(), axis.z(), r.choice->recipe, r.choice->chosen.score.warps, angle);
      if (angle > 20 || r.choice->chosen.score.warps > 100) ++failures, fmt::print("\nFAIL: rotated {} {}\n\n", m.name, k);
    }
  }

  if (sweep) {
    fmt::print("\n### Against an exhaustive sweep\n\nPlanes through the area centroid, normals every 5 degrees over the "
               "hemisphere (rings of constant polar angle, 5-degree arcs along each), all screened, the 5 best "
               "finished with the exact pipeline; the automatic choice's exact score against the sweep's best.\n\n"
               "| model | sweep planes | sweep best | sweep score | auto score | auto / best | sweep ms |\n|---|---|---|---|---|---|---|\n");
    for (const Model& m : kModels) {
      const std::string path = (root / "examples/meshes" / m.mesh).string();
      geom::SurfaceJob job = job_for(m, path);
      const auto t0 = Clock::now();
      const geom::PreparedSurface prep = geom::prepare_surface(job);
      geom::Mesh mm = prep.mesh;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      double area = 0;
      for (int f = 0; f < mm.faces(); ++f) {
        const Eigen::Vector3d a = mm.vertex(mm.F(f, 0)), b = mm.vertex(mm.F(f, 1)), d = mm.vertex(mm.F(f, 2));
        const double w = 0.5 * (b - a).cross(d - a).norm();
        c += w * (a + b + d) / 3;
        area += w;
      }
      c /= area;
      std::vector<geom::SourceCandidate> list;
      for (int ti = 0; ti <= 18; ++ti) {
        const double th = ti * 5.0 * std::numbers::pi / 180;
        const int n_phi = ti == 0 ? 1 : std::max(1, static_cast<int>(std::round(360.0 * std::sin(th) / 5.0)));
        for (int pi = 0; pi < n_phi; ++pi) {
          const double ph = 2 * std::numbers::pi * pi / n_phi;
          if (ti == 18 && ph >= std::numbers::pi - 1e-9) continue;  // the equator's other half repeats
          geom::SourceCandidate s;
          s.family = "planes";
          s.spec.kind = geom::SourceKind::plane;
          s.spec.normal = {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
          s.spec.point = {c.x(), c.y(), c.z()};
          list.push_back(s);
        }
      }
      const std::size_t planes = list.size();
      geom::Screening sc = geom::screen_candidates(mm, job, std::move(list));
      geom::SourceCandidate best;
      bool have = false;
      for (std::size_t i = 0; i < std::min<std::size_t>(5, sc.ranked.size()); ++i) {
        geom::SourceCandidate cand = sc.ranked[i];
        cand.score = compiler::exact_score(job, prep, cand.spec, sc.mirror);
        if (!have || geom::better(cand.score, best.score)) best = cand, have = true;
      }
      const double t_sweep = ms(t0);
      geom::SurfaceJob autom = job;
      autom.source.kind = geom::SourceKind::automatic;
      const compiler::SurfaceResult r = compiler::compile_surface(autom);
      const double a = r.choice->chosen.score.total, b = best.score.total;
      fmt::print("| {} | {} | `{}` | {} | {} | {:.3f} | {:.0f} |\n", m.name, planes, geom::recipe_text(best.spec),
                 describe(best.score), describe(r.choice->chosen.score), b > 0 ? a / b : 1.0, t_sweep);
      if (a > 1.05 * b + 1e-9) ++failures, fmt::print("\nFAIL: {} auto scores {:.3f}, sweep best {:.3f}\n\n", m.name, a, b);
    }
  }
  fmt::print("\n{}\n", failures ? fmt::format("{} check(s) FAILED", failures) : std::string("all checks hold"));
  return failures ? 1 : 0;
}
