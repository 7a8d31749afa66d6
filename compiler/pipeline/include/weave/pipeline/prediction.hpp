// Stage "predict": the fabric a piece's W-code weaves, laid on the piece's own surface, and the flat-woven control.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "weave/compiler/stitch_output.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/exports/page.hpp"
#include "weave/geom/job.hpp"
#include "weave/geom/mesh.hpp"
#include "weave/lang/recipe.hpp"
#include "weave/predict/predict.hpp"
#include "weave/wcode/program.hpp"

namespace weave::pipeline {

/// The form a surface piece is woven for: its mesh file as read (mm), or its stdlib surface
/// meshed as the pipeline meshes it. Throws diag::UserError like the surface input pass.
/// Precondition: piece.surface is set.
geom::Mesh target_form(const lang::Piece& piece);

/// The picks' positions in the compiler's stitch mesh (initial positions only): per face of
/// knitting row i, each corner on warp j is a sample of weaving row i + 1, warp j.
std::vector<predict::NodeSample> stitch_samples(const compiler::KnittedMesh& mesh);

struct PiecePrediction {
  predict::Fabric fabric;
  predict::Prediction prediction;
  predict::Prediction flat;  ///< the same piece woven flat (predict::flat_woven)
  predict::Fabric flat_fabric;  ///< its fabric on every other row and warp (predict::coarsened; empty without the flat control)
  double warn_strain_pct = 0;   ///< the options' threshold (the strain colours' top is twice it)
  std::string ply;           ///< `<piece>.predicted.ply`
  double ms = 0;             ///< the prediction's wall time (the flat control excluded)
  nlohmann::ordered_json json;  ///< the report's `prediction` (docs/predict.md)
};

/// Predicts `program` (a checked W-code; `file` names it in errors) on `target`, starting from
/// `samples` (empty: predict::initial_on_form), and the flat-woven control when `flat_control`.
/// Throws diag::UserError for a W-code without @stitch or @row length_mm.
PiecePrediction predict_program(const wcode::Program& program, const std::string& file, const geom::Mesh& target,
                                const std::vector<predict::NodeSample>& samples, bool flat_control,
                                const predict::PredictOptions& options = {});
/// The same, laying `fabric`: predict::fabric_of(program, file), made already by the caller
/// (moved into the result's `fabric`, not made again).
PiecePrediction predict_program(const wcode::Program& program, predict::Fabric fabric, const std::string& file,
                                const geom::Mesh& target, const std::vector<predict::NodeSample>& samples,
                                bool flat_control, const predict::PredictOptions& options = {});

/// `<piece>.strain.png`: the knitting-map grid of `pp`'s fabric, each pick (node) coloured by its
/// strain (Prediction::node_strain) on a scale whose top is twice the warning threshold.
std::string strain_map_png(const PiecePrediction& pp);

/// What the page shows of `pp` (with its flat control) laid on `target`: both fabrics, each
/// thinned to at most `max_cells` cells (the cells of every step-th row) with their nodes' strain,
/// the coverage histogram (the share of the target's area, a third of each face's area to each of
/// its vertices, by the vertex's distance to each fabric: bins 0-0.5, 0.5-1, 1-2, 2-3, 3-5, > 5 mm),
/// the figures side by side and the verdict. O(target vertices x log cells + cells).
exports::PredictionView page_prediction(const PiecePrediction& pp, const geom::Mesh& target, int max_cells);

/// What `weave compile` adds to a surface piece from its prediction.
struct CompilePrediction {
  std::string error;                        ///< why there is no prediction ("" when there is one)
  bool internal = false;                    ///< `error` is an internal error (a bug): compile() ends with exit 3
  nlohmann::ordered_json json;              ///< the report's `prediction` (`{"error": ...}` for an internal error)
  std::string ply, strain_png;              ///< `<piece>.predicted.ply`, `<piece>.strain.png` (empty on error)
  std::optional<exports::PredictionView> page;  ///< what the piece's page shows of it
  std::vector<geom::PassTiming> timings;    ///< `predict`, `predict_outputs`
};

/// `weave compile`'s prediction of one surface piece: `program`, its W-code, laid on
/// target_form(piece) from `samples`, with the flat control, its files and its page view. The
/// first 8 of its warnings (then a note counting them all) go into `warnings` at `where`, the
/// piece's `surface =`. A fabric whose lay would need more than `budget_bytes` (about 5 KB a pick;
/// the compile passes memory_budget_bytes()) is not laid: `error` says why, and so does a warning
/// at `where`, and the compile's other outputs are written without it. An internal error (a bug)
/// is returned, not thrown: `internal`, `error` its message, `json` `{"error": ...}`, so that
/// compile() writes every other output before it reports the bug (exit 3; docs/predict.md, "An
/// internal error in the prediction"). Bad input (diag::UserError) and out of memory still throw.
/// The test hook WEAVE_TEST_PREDICTION_BUG=PIECE (docs/testing.md) makes it return such an
/// internal error for the piece named PIECE.
CompilePrediction predict_for_compile(const lang::Piece& piece, const wcode::Program& program,
                                      const std::vector<predict::NodeSample>& samples, const diag::Location& where,
                                      diag::Diagnostics& warnings, double budget_bytes);

/// What predict_for_compile() makes of an exception (`error`) from the prediction: an internal
/// error (any std::exception but these two) is returned as `internal`, `error` "an internal error,
/// a bug in weave (please report it with the recipe): WHAT", `json` `{"error": error}`; bad input
/// (diag::UserError, exit 1) and out of memory (std::bad_alloc) are thrown again.
CompilePrediction prediction_failure(std::exception_ptr error);

}  // namespace weave::pipeline
