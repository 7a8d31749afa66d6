// The predict stage: target form, initial positions from the stitch mesh, the prediction and its flat-woven control.
#include "weave/pipeline/prediction.hpp"

#include <algorithm>
#include <chrono>
#include <map>

#include <fmt/core.h>

#include "weave/geom/parametric_surface.hpp"
#include "weave/geom/read_mesh_file.hpp"
#include "weave/pipeline/shape.hpp"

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
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PiecePrediction out;
  out.fabric = predict::fabric_of(program, file);
  auto initial = [&](const predict::Fabric& f) {
    return samples.empty() ? predict::initial_on_form(f, target) : predict::initial_from_samples(f, samples);
  };
  out.prediction = predict::predict(out.fabric, target, initial(out.fabric), options);
  out.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  out.ply = predict::predicted_ply(out.fabric, out.prediction, options.warn_strain_pct);
  out.json = predict::to_json(out.prediction);
  out.json["ms"] = out.ms;
  if (flat_control) {
    const predict::Fabric flat = predict::fabric_of(predict::flat_woven(program), file);
    predict::PredictOptions o = options;
    o.free_shape = false;
    o.lay.max_iterations = std::min(o.lay.max_iterations, kFlatIterations);
    out.flat = predict::predict(flat, target, initial(flat), o);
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

}  // namespace weave::pipeline
