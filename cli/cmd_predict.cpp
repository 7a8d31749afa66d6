// `weave predict`: the fabric a W-code weaves, laid on a target form (a mesh or a recipe's piece), with strain and coverage.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "command.hpp"
#include "json_summary.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/geom/read_mesh_file.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/predict/closest_points.hpp"
#include "weave/pipeline/prediction.hpp"
#include "weave/pipeline/shape.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace weave::cli {

namespace {

// CLI11's ranges let `nan` through (every comparison with it is false): the number options
// must be finite too, or the solver runs on a NaN threshold (silently wrong figures).
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0') return "";  // not a number: the conversion says so
        return std::isfinite(x) ? "" : "must be a finite number, got `" + v + "`";
      },
      "");
}

struct PredictCliOptions {
  std::string file;
  std::string target;
  std::string output;
  std::string stdlib;
  double warn_pct = 4.0;
  int iterations = predict::LayOptions{}.max_iterations;
  int coarse_iterations = predict::PredictOptions{}.coarse_iterations;
  double gradient_tol = predict::LayOptions{}.gradient_tol;
  double lock_deg = predict::Weights{}.lock_deg;
  double fit_edge = predict::Weights{}.edge;
  std::string solver = predict::LayOptions{}.method == predict::Method::lbfgs ? "lbfgs" : "anderson";
  double lbfgs_tol = predict::LayOptions{}.lbfgs_tol;
  std::string rests = "none";
  bool clip_floats = false;
  bool json = false;
};

bool is_recipe(const std::string& path) { return path.size() > 6 && path.compare(path.size() - 6, 6, ".weave") == 0; }

struct Target {
  geom::Mesh mesh;
  std::vector<predict::NodeSample> samples;  ///< the compiler's stitch positions (recipes only)
};

// --target RECIPE[:PIECE]: the piece's surface, and the compiler's stitches as initial positions.
Target recipe_target(const std::string& path, std::string piece, const PredictCliOptions& o, const wcode::Program& program) {
  lang::LoadOptions load;
  load.stdlib_dir = o.stdlib;
  load.piece = piece;
  const lang::Recipe recipe = lang::load_recipe(path, load);
  if (piece.empty()) {
    if (const wcode::Directive* job = wcode::header_directive(program, "job"); job && job->text("piece") &&
                                                                              recipe.find_piece(*job->text("piece")))
      piece = *job->text("piece");
    else if (recipe.pieces.size() == 1)
      piece = recipe.pieces.front().name;
  }
  const lang::Piece* p = piece.empty() ? nullptr : recipe.find_piece(piece);
  if (!p)
    throw diag::UserError(diag::Diagnostic::at(
        diag::Severity::error, diag::Location{path, 0, 0},
        piece.empty() ? "--target: this recipe has several pieces and the W-code names none of them: write RECIPE:PIECE"
                      : fmt::format("--target: no piece `{}` in this recipe", piece)));
  if (!p->surface)
    throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, p->knitmap_where,
                                               fmt::format("--target: piece `{}` is a chart: it has no surface to lay "
                                                           "the fabric on (give a mesh, or a surface piece)",
                                                           p->name)));
  Target t;
  t.mesh = pipeline::target_form(*p);
  diag::Diagnostics warnings;
  pipeline::Shape shape = pipeline::make_shape(*p, recipe.machine_of(*p), "", "", warnings);
  if (shape.stitch_mesh) t.samples = pipeline::stitch_samples(*shape.stitch_mesh);
  return t;
}

Target load_target(const PredictCliOptions& o, const wcode::Program& program) {
  std::string path = o.target, piece;
  if (const auto colon = path.rfind(':'); colon != std::string::npos && is_recipe(path.substr(0, colon))) {
    piece = path.substr(colon + 1);
    path = path.substr(0, colon);
  }
  if (is_recipe(path)) return recipe_target(path, piece, o, program);
  Target t;
  t.mesh = geom::read_mesh_file(path, 1.0, diag::Location{path, 0, 0}).mesh;
  double area = 0;
  for (int f = 0; f < t.mesh.faces(); ++f)
    area += (t.mesh.vertex(t.mesh.F(f, 1)) - t.mesh.vertex(t.mesh.F(f, 0)))
                .cross(t.mesh.vertex(t.mesh.F(f, 2)) - t.mesh.vertex(t.mesh.F(f, 0)))
                .norm();
  if (!(area > 0))
    throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, diag::Location{path, 0, 0},
                                               "--target: the mesh has no triangle of positive area to lay the fabric on"));
  return t;
}

int run_predict(const PredictCliOptions& o) {
  auto src = diag::SourceFile::load(o.file, diag::InputKind::wcode);
  wcode::CheckResult r = wcode::check_wcode(*src);
  r.diagnostics.print(stderr);
  if (!r.ok()) return bad_input;
  if (!o.output.empty()) diag::check_output_path(o.output, false);
  const Target target = load_target(o, r.program);
  // Rests from the start are the compiler's stitch distances only with a recipe target: a mesh target's
  // start is the map's grid moved onto the form, whose picks can land on one point (rests of 0, strains
  // of 1e17 %), and whose distances are no length anyone meant.
  if (o.rests != "none" && target.samples.empty()) {
    fmt::print(stderr,
               "weave predict: --rests-from-start {} needs the compiler's stitches as the start: give the recipe as the "
               "target (--target RECIPE.weave[:PIECE]), not a mesh\n",
               o.rests);
    return bad_usage;
  }
  // The fitting pulls the fabric's edge to the form's boundary curve; a closed form has none, and the
  // solver then leaves the term out (lay_fabric.hpp). Say so instead of printing the unfitted lay as fitted.
  if (o.fit_edge > 0 && !predict::ClosestPoints(target.mesh.V, target.mesh.F).has_boundary())
    fmt::print(stderr,
               "{}: warning: --fit-edge {}: the form is closed (no edge of it borders one triangle only), so there is no "
               "boundary to fit the fabric's edge to; the edge is pulled onto the form's surface only, as with --fit-edge 0\n",
               o.target, o.fit_edge);
  predict::PredictOptions options;
  options.warn_strain_pct = o.warn_pct;
  options.lay.max_iterations = o.iterations;
  options.coarse_iterations = o.coarse_iterations;
  options.lay.gradient_tol = o.gradient_tol;
  options.lay.weights.lock_deg = o.lock_deg;
  options.lay.weights.edge = o.fit_edge;
  options.lay.method = o.solver == "lbfgs" ? predict::Method::lbfgs : predict::Method::anderson;
  options.lay.lbfgs_tol = o.lbfgs_tol;
  options.clip_floats = o.clip_floats;
  for (const predict::Rests which : {predict::Rests::floats, predict::Rests::warp, predict::Rests::weft, predict::Rests::all})
    if (o.rests == predict::rests_name(which)) options.rests = which;
  if (options.rests != predict::Rests::wcode)
    fmt::print(stderr,
               "{}: note: --rests-from-start {}: those rests are the distances between their picks at the start (the "
               "compiler's stitches), not the W-code's: a diagnosis of whose miss it is, not a prediction of this W-code\n",
               src->path(), o.rests);
  pipeline::PiecePrediction p = pipeline::predict_program(r.program, src->path(), target.mesh, target.samples,
                                                          /*flat_control=*/false, options);
  if (!o.output.empty()) diag::write_file_atomic(o.output, p.ply);
  // As --rests-from-start does: the figures that follow are not the fabric this W-code weaves.
  if (p.prediction.floats_clipped >= 0)
    fmt::print(stderr,
               "{}: note: --clip-floats: {} float{} left out of the fabric, as if cut after weaving: a measure, not what this "
               "W-code weaves\n",
               src->path(), p.prediction.floats_clipped, p.prediction.floats_clipped == 1 ? "" : "s");
  for (const predict::Warning& w : p.prediction.warnings) fmt::print(stderr, "{}: warning: {}\n", src->path(), w.message);
  if (o.json) {
    print_json(p.json);
    return ok;
  }
  const predict::Prediction& x = p.prediction;
  // A fabric without a woven cell covers nothing (Prediction::target_distance_mm empty), and with no
  // segment strained Worst names no pick (rows and warps are 1-based: 0 is none): say so.
  const bool covers = !x.target_distance_mm.empty();
  const std::string coverage =
      covers ? fmt::format("coverage mean {:.2f} mm, p95 {:.2f} mm, max {:.2f} mm, {:.1f} % within 1 mm", x.coverage_mm.mean,
                           x.coverage_mm.p95, x.coverage_mm.max, 100 * x.within_1mm)
             : std::string("no coverage: the fabric has no area (no cell is woven)");
  fmt::print("{}: strain mean {:.2f} %, p95 {:.2f} %, max {:.1f} %; {}; free shape p95 {:.2f} mm; {} warnings ({} ms)\n",
             src->path(), x.strain_pct.mean, x.strain_pct.p95, x.strain_pct.max, coverage, x.free_mm.p95, x.warnings.size(),
             static_cast<int>(p.ms));
  const predict::Worst& w = x.worst;
  const std::string strained =
      w.thread == predict::Thread::warp
          ? fmt::format("warp {} between rows {} and {}", w.from.warp, w.from.row, w.to.row)
          : fmt::format("the weft of row {}, warps {}-{}", w.from.row, w.from.warp, w.to.warp);
  // Slack (laid shorter than its rest: a float the lay shortens) or stretched: they call for opposite fixes.
  const std::string sense = fmt::format("{}: laid {:.2f} of {:.2f} mm", w.strain_laid_mm < w.strain_rest_mm ? "slack" : "stretched",
                                        w.strain_laid_mm, w.strain_rest_mm);
  const std::string worst_strain =
      w.from.row == 0 ? std::string("worst strain: none, no segment is strained")
                      : fmt::format("worst strain {:.1f} % ({}) in {}, near ({:.1f}, {:.1f}, {:.1f}) mm", w.strain_pct, sense, strained,
                                    w.strain_near.x(), w.strain_near.y(), w.strain_near.z());
  const std::string missed =
      covers && w.coverage_pick.row > 0
          ? fmt::format("worst coverage {:.2f} mm at ({:.1f}, {:.1f}, {:.1f}) mm, beside the pick of row {}, warp {} ({:.2f} mm away)",
                        w.coverage_mm, w.coverage_at.x(), w.coverage_at.y(), w.coverage_at.z(), w.coverage_pick.row,
                        w.coverage_pick.warp, w.coverage_pick_mm)
          : std::string("no coverage: the fabric has no area");
  fmt::print("{}: {}; {}\n", src->path(), worst_strain, missed);
  return ok;
}

}  // namespace

void register_predict(Registry& r) {
  auto o = std::make_shared<PredictCliOptions>();
  CLI::App* app = r.add("predict",
                        "Predict the fabric a W-code weaves on its target form: strain of warp and weft, coverage, free "
                        "shape, warnings naming warps and rows (docs/predict.md)",
                        [o] { return run_predict(*o); });
  app->add_option("FILE", o->file, "the W-code (.wcode; '-' = stdin)")->required()->type_name("JOB.wcode");
  app->add_option("--target", o->target,
                  "the form: a mesh in mm (.obj .off .ply .stl), or a recipe RECIPE.weave[:PIECE] (its piece's surface; "
                  "the compiler's stitches give the initial positions)")
      ->required()
      ->type_name("MESH|RECIPE[:PIECE]");
  app->add_option("-o,--output", o->output, "write the laid fabric as PLY, coloured by strain")->type_name("PRED.ply");
  app->add_option("--warn-strain", o->warn_pct, "name warps and rows whose mean strain exceeds this (%)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(finite_number());
  app->add_option("--iterations", o->iterations, "the solver's iteration cap on the form")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app->add_option("--coarse-iterations", o->coarse_iterations,
                  "lay the coarse fabric (every other row and warp) this many iterations first and start from it (0: off; docs/predict.md)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  app->add_option("--gradient-tol", o->gradient_tol,
                  "stop when the energy's gradient falls to this share of the start's (0: off; docs/predict.md)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0))
      ->check(finite_number());
  app->add_option("--shear-lock", o->lock_deg,
                  "the weave's shear locking angle in degrees from square (90: shears freely; docs/predict.md)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0))
      ->check(finite_number());
  app->add_option("--fit-edge", o->fit_edge,
                  "fit the fabric's edge (each row's turns, the first and last rows) to the form's boundary at this "
                  "weight per node (0: off; docs/predict.md, \"Fitted onto the form\")")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0))
      ->check(finite_number());
  app->add_option("--solver", o->solver,
                  "the lay's solver: anderson (projective dynamics with Anderson acceleration) or lbfgs (quasi-Newton; docs/predict.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"anderson", "lbfgs"}));
  app->add_option("--lbfgs-tol", o->lbfgs_tol,
                  "lbfgs: stop when the energy fell by at most this share of itself over the last 5 iterations (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0))
      ->check(finite_number());
  app->add_option("--rests-from-start", o->rests,
                  "a diagnosis: lay with these rests taken from the start (the compiler's stitches) instead of the W-code: "
                  "none, floats, warp, weft or all; needs a recipe target (docs/predict.md, \"The vests' maxima\")")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "floats", "warp", "weft", "all"}));
  app->add_flag("--clip-floats", o->clip_floats,
                "lay the fabric without its floats, as if they were cut after weaving (measured, not the default; "
                "docs/predict.md, \"The vests' maxima\")");
  app->add_option("--stdlib", o->stdlib, "folder of the standard library modules (recipe targets)");
  app->add_flag("--json", o->json, "print the prediction as one JSON document on stdout (docs/predict.md)");
}

}  // namespace weave::cli
