// The predict stage: target form, initial positions from the stitch mesh, the prediction and its flat-woven control.
#include "weave/pipeline/prediction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>

#include <fmt/core.h>
#include <tbb/parallel_invoke.h>

#include "weave/geom/parametric_surface.hpp"
#include "weave/geom/read_mesh_file.hpp"
#include "weave/pipeline/shape.hpp"
#include <Eigen/Geometry>

#include "weave/predict/coarse.hpp"
#include "weave/wcode/strain_plot.hpp"

namespace weave::pipeline {

namespace {
// The flat control only has to show how much fabric has no room on the form: a short solve.
// Its excess area is settled by then (hemisphere_72: 55.2 % after 15 iterations, 54.9 % after
// 40; triple_peak_58: 168 %, 170 %), its strain and shear are not (they fall from about 20 % and
// 50 deg to 3-6 % and 33-37 deg by 40), so the verdict compares areas only.
constexpr int kFlatIterations = 15;
}  // namespace

geom::Mesh target_form(const lang::Piece& piece) {
  const geom::SurfaceJob job = surface_job(piece);
  if (job.surface.kind == geom::SurfaceKind::mesh_file)
    return geom::read_mesh_file(job.surface.path, job.surface.mm_per_unit, job.surface.where).mesh;
  return geom::parametric_surface(job.surface,
                                  geom::stdlib_edge_mm(job.surface, job.stitch_width_mm, job.stitch_height_mm));
}

std::vector<predict::NodeSample> stitch_samples(const compiler::KnittedMesh& mesh) {
  std::vector<int> warp_of(mesh.vertices.size(), 0);
  for (const auto& w : mesh.warps)
    for (int v : w.v) warp_of[static_cast<std::size_t>(v)] = w.warp;
  std::vector<predict::NodeSample> out;
  for (const auto& f : mesh.faces)
    for (int v : f.v)
      if (const int j = warp_of[static_cast<std::size_t>(v)])
        out.push_back({f.row + 1, j, mesh.vertices[static_cast<std::size_t>(v)]});
  return out;
}

PiecePrediction predict_program(const wcode::Program& program, const std::string& file, const geom::Mesh& target,
                                const std::vector<predict::NodeSample>& samples, bool flat_control,
                                const predict::PredictOptions& options) {
  return predict_program(program, predict::fabric_of(program, file), file, target, samples, flat_control, options);
}

PiecePrediction predict_program(const wcode::Program& program, predict::Fabric fabric, const std::string& file,
                                const geom::Mesh& target, const std::vector<predict::NodeSample>& samples,
                                bool flat_control, const predict::PredictOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PiecePrediction out;
  out.fabric = std::move(fabric);
  out.warn_strain_pct = options.warn_strain_pct;
  auto initial = [&](const predict::Fabric& f) {
    return samples.empty() ? predict::initial_on_form(f, target) : predict::initial_from_samples(f, samples);
  };
  // The flat control is independent of this W-code's fabric: it is solved on another core
  // meanwhile (each solve is serial and deterministic: the same bits on any number of cores).
  auto flat_solve = [&] {
    if (!flat_control) return;
    // On every other row and warp: its excess area is what the verdict compares.
    const predict::Fabric fine = predict::fabric_of(predict::flat_woven(program), file);
    predict::CoarseFabric coarse = predict::coarsened(fine);
    out.flat_fabric = std::move(coarse.fabric);
    predict::PredictOptions o = options;
    o.free_shape = false;
    o.coarse_iterations = 0;  // already coarse
    o.lay.max_iterations = std::min(o.lay.max_iterations, kFlatIterations);
    o.lay.weights = predict::coarse_weights(o.lay.weights);
    out.flat = predict::predict(out.flat_fabric, target, predict::restrict_to(coarse, initial(fine)), o);
  };
  tbb::parallel_invoke([&] { out.prediction = predict::predict(out.fabric, target, initial(out.fabric), options); },
                       flat_solve);
  out.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  out.ply = predict::predicted_ply(out.fabric, out.prediction, options.warn_strain_pct);
  out.json = predict::to_json(out.prediction);
  out.json["ms"] = out.ms;
  if (flat_control) {
    const predict::Prediction& a = out.prediction;
    const predict::Prediction& b = out.flat;
    // The paper's 2D vs 3D: flat fabric has to fold over itself (overlap) or shear to lie on a
    // doubly curved form; the 3D-woven piece should need neither.
    const double share_a = a.target_area_mm2 > 0 ? a.excess_area_mm2 / a.target_area_mm2 : 0;
    const double share_b = b.target_area_mm2 > 0 ? b.excess_area_mm2 / b.target_area_mm2 : 0;
    const bool better = share_a < share_b;
    out.json["flat_woven"] = {{"strain_pct", {{"mean", b.strain_pct.mean}, {"p95", b.strain_pct.p95}, {"max", b.strain_pct.max}}},
                              {"shear_deg", {{"mean", b.shear_deg.mean}, {"p95", b.shear_deg.p95}, {"max", b.shear_deg.max}}},
                              {"coverage_mm",
                               {{"mean", b.coverage_mm.mean}, {"p95", b.coverage_mm.p95}, {"max", b.coverage_mm.max},
                                {"within_1mm", b.within_1mm}}},
                              {"excess_area_mm2", b.excess_area_mm2},
                              {"overlap_area_mm2", b.overlap_area_mm2},
                              {"iterations", b.iterations}};
    out.json["fits_better_than_flat"] = better;
    out.json["verdict"] = fmt::format(
        "{}: excess fabric {:.1f} % of the form's area against {:.1f} % for the same piece woven flat (every warp "
        "released every row; overlap {:.0f} mm2 against {:.0f} mm2)",
        better ? "the 3D-woven piece fits its form better than flat weaving"
               : "flat weaving fits this form no worse than this W-code",
        100 * share_a, 100 * share_b, a.overlap_area_mm2, b.overlap_area_mm2);
  }
  return out;
}

namespace {

wcode::StrainScale scale_of(const PiecePrediction& pp) {
  wcode::StrainScale s;
  if (pp.warn_strain_pct > 0) s.top_pct = 2 * pp.warn_strain_pct;
  return s;
}

// The cells of every step-th row (step the smallest that keeps at most max_cells), their nodes
// renumbered, with each node's strain.
exports::LaidFabric laid_fabric(const predict::Fabric& f, const predict::Prediction& p, int max_cells) {
  exports::LaidFabric out;
  const auto cells = static_cast<long long>(f.cells.size());
  out.step = cells > max_cells ? static_cast<int>((cells + max_cells - 1) / std::max(1, max_cells)) : 1;
  std::vector<int> number(f.nodes.size(), -1);
  for (const predict::Cell& c : f.cells) {
    if (c.row % out.step != 0) continue;
    for (int v : c.v) {
      int& n = number[static_cast<std::size_t>(v)];
      if (n < 0) {
        n = static_cast<int>(out.strain_pct.size());
        for (int k = 0; k < 3; ++k) out.positions.push_back(p.laid(v, k));
        out.strain_pct.push_back(static_cast<std::size_t>(v) < p.node_strain.size() ? p.node_strain[static_cast<std::size_t>(v)] : 0.0);
      }
      out.quads.push_back(n);
    }
  }
  return out;
}

// Per target vertex its share of the target's area (a third of each face's).
std::vector<double> vertex_areas(const geom::Mesh& m) {
  std::vector<double> a(static_cast<std::size_t>(m.vertices()), 0.0);
  for (int t = 0; t < m.faces(); ++t) {
    const Eigen::Vector3d p = m.vertex(m.F(t, 0)), q = m.vertex(m.F(t, 1)), r = m.vertex(m.F(t, 2));
    const double area = 0.5 * (q - p).cross(r - p).norm();
    for (int k = 0; k < 3; ++k) a[static_cast<std::size_t>(m.F(t, k))] += area / 3;
  }
  return a;
}

// The target's area share in each bin of its vertices' distance to the laid fabric (the
// prediction measured them for its coverage figures).
std::vector<double> coverage_shares(const predict::Prediction& p, const std::vector<double>& area,
                                    const std::vector<double>& edges) {
  std::vector<double> share(edges.size(), 0.0);
  double total = 0;
  for (double a : area) total += a;
  if (p.target_distance_mm.size() != area.size() || total <= 0) {
    share.back() = 1;  // no fabric: all of the form is far from it
    return share;
  }
  for (std::size_t v = 0; v < area.size(); ++v) {
    const double d = p.target_distance_mm[v];
    if (d < 0) continue;  // a vertex without area
    std::size_t b = 0;
    while (b + 1 < edges.size() && d >= edges[b + 1]) ++b;
    share[b] += area[v] / total;
  }
  return share;
}

std::string fmt_figures(const predict::Figures& f, const char* unit) {
  return fmt::format("mean {:.2f}, p95 {:.2f}, max {:.2f} {}", f.mean, f.p95, f.max, unit);
}

}  // namespace

std::string strain_map_png(const PiecePrediction& pp) {
  const predict::Fabric& f = pp.fabric;
  std::vector<double> grid(static_cast<std::size_t>(f.rows) * static_cast<std::size_t>(f.warps), -1.0);
  for (std::size_t i = 0; i < f.nodes.size() && i < pp.prediction.node_strain.size(); ++i)
    grid[static_cast<std::size_t>(f.nodes[i].row - 1) * static_cast<std::size_t>(f.warps) +
         static_cast<std::size_t>(f.nodes[i].warp - 1)] = pp.prediction.node_strain[i];
  return wcode::strain_png(f.rows, f.warps, grid, scale_of(pp));
}

exports::PredictionView page_prediction(const PiecePrediction& pp, const geom::Mesh& target, int max_cells) {
  exports::PredictionView v;
  v.scale = scale_of(pp);
  v.woven = laid_fabric(pp.fabric, pp.prediction, max_cells);
  v.flat = laid_fabric(pp.flat_fabric, pp.flat, max_cells);
  const std::vector<double> edges{0, 0.5, 1, 2, 3, 5};
  const std::vector<double> area = vertex_areas(target);
  const auto woven = coverage_shares(pp.prediction, area, edges);
  const auto flat = pp.flat_fabric.cells.empty() ? std::vector<double>(edges.size(), 0.0)
                                                 : coverage_shares(pp.flat, area, edges);
  for (std::size_t b = 0; b < edges.size(); ++b)
    v.coverage.push_back({edges[b], b + 1 < edges.size() ? edges[b + 1] : std::numeric_limits<double>::infinity(), woven[b], flat[b]});
  const predict::Prediction& a = pp.prediction;
  const predict::Prediction& f = pp.flat;
  v.figures = {{"strain (%)", fmt_figures(a.strain_pct, "%"), fmt_figures(f.strain_pct, "%")},
               {"shear (deg)", fmt_figures(a.shear_deg, "deg"), fmt_figures(f.shear_deg, "deg")},
               {"coverage (mm)", fmt_figures(a.coverage_mm, "mm"), fmt_figures(f.coverage_mm, "mm")},
               {"form within 1 mm", fmt::format("{:.1f} %", 100 * a.within_1mm), fmt::format("{:.1f} %", 100 * f.within_1mm)},
               {"excess fabric (mm2)", fmt::format("{:.0f}", a.excess_area_mm2), fmt::format("{:.0f}", f.excess_area_mm2)}};
  if (auto it = pp.json.find("verdict"); it != pp.json.end() && it->is_string()) v.verdict = it->get<std::string>();
  return v;
}

namespace {

using Clock = std::chrono::steady_clock;

// The lay's memory per pick (its factorised matrix, the solver's state, the flat control and the
// free shape): 3.5-5.2 KB measured (docs/predict.md, "On by default"), about ten times the
// geometry's per stitch, which is all the size guard (fit_surface) counts.
constexpr double kBytesPerPick = 5000;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

CompilePrediction predicted_piece(const lang::Piece& piece, const wcode::Program& program,
                                  const std::vector<predict::NodeSample>& samples, const diag::Location& where,
                                  diag::Diagnostics& warnings, double budget_bytes) {
  using diag::Diagnostic;
  using diag::Severity;
  CompilePrediction out;
  auto t0 = Clock::now();
  // Made once: its picks are judged against the budget, then it is laid.
  predict::Fabric fabric = predict::fabric_of(program, piece.name + ".wcode");
  const std::size_t picks = fabric.nodes.size();
  if (kBytesPerPick * static_cast<double>(picks) > budget_bytes) {
    out.error = fmt::format("its {} picks would need about {} MB, more than the {} MB weave may use here (a larger "
                            "stitch height makes fewer picks)",
                            picks, std::llround(kBytesPerPick * static_cast<double>(picks) / 1e6),
                            std::llround(budget_bytes / 1e6));
    warnings.add(Diagnostic::at(Severity::warning, where,
                                fmt::format("piece {}: no shape prediction: {}; the W-code and the other outputs are "
                                            "written without it (no {}.predicted.ply or .strain.png)",
                                            piece.name, out.error, piece.name)));
    return out;
  }
  const geom::Mesh form = target_form(piece);
  PiecePrediction pp =
      predict_program(program, std::move(fabric), piece.name + ".wcode", form, samples, /*flat_control=*/true);
  out.timings.push_back({"predict", ms_since(t0)});
  t0 = Clock::now();
  out.strain_png = strain_map_png(pp);
  // Two fabrics on the page: half the page's faces each.
  out.page = page_prediction(pp, form, exports::kPageMaxFaces / 2);
  out.timings.push_back({"predict_outputs", ms_since(t0)});
  out.ply = std::move(pp.ply);
  out.json = std::move(pp.json);
  constexpr std::size_t kShown = 8;
  const std::vector<predict::Warning>& named = pp.prediction.warnings;
  for (std::size_t k = 0; k < named.size() && k < kShown; ++k)
    warnings.add(Diagnostic::at(Severity::warning, where, fmt::format("piece {}: prediction: {}", piece.name, named[k].message)));
  if (named.size() > kShown)
    warnings.add(Diagnostic::at(Severity::note, where,
                                fmt::format("piece {}: the prediction named {} warps and row runs in all; every one is "
                                            "under `prediction.warnings` in {}.report.json",
                                            piece.name, named.size(), piece.name)));
  return out;
}

}  // namespace

CompilePrediction prediction_failure(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const diag::UserError&) {
    throw;  // bad input (a mesh that changed since the surface read it): the compile's exit 1
  } catch (const std::exception& e) {
    CompilePrediction out;
    out.internal = true;
    out.error = fmt::format("an internal error, a bug in weave (please report it with the recipe): {}", e.what());
    out.json = {{"error", out.error}};
    return out;
  }
}

namespace {

// A test hook (docs/testing.md): WEAVE_TEST_PREDICTION_BUG=PIECE makes the prediction of the
// piece named PIECE break as a bug would (an internal error), so that a test can run what follows
// one (the outputs written, the CLI's exit 3). Unset, it never fires.
void prediction_bug_hook(const lang::Piece& piece) {
  const char* name = std::getenv("WEAVE_TEST_PREDICTION_BUG");
  if (name && piece.name == name)
    throw diag::InternalError("WEAVE_TEST_PREDICTION_BUG: the test hook's internal error (not a real bug)");
}

}  // namespace

CompilePrediction predict_for_compile(const lang::Piece& piece, const wcode::Program& program,
                                      const std::vector<predict::NodeSample>& samples, const diag::Location& where,
                                      diag::Diagnostics& warnings, double budget_bytes) {
  try {
    prediction_bug_hook(piece);
    return predicted_piece(piece, program, samples, where, warnings, budget_bytes);
  } catch (...) {
    return prediction_failure(std::current_exception());
  }
}

}  // namespace weave::pipeline
