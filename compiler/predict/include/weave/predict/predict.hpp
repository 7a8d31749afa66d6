// Shape prediction: the fabric a W-code weaves, laid on its target form, with its strain, coverage and free shape.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "weave/geom/mesh.hpp"
#include "weave/predict/fabric.hpp"
#include "weave/predict/lay_fabric.hpp"

namespace weave::predict {

struct Figures {
  double mean = 0, p95 = 0, max = 0;
};

/// A warp (1-based) or a run of rows [first, last] whose mean strain exceeds the threshold.
struct Warning {
  std::optional<int> warp;
  std::optional<std::pair<int, int>> rows;
  double strain_pct = 0;
  std::string message;
};

/// Which rest lengths the lay takes from the start (the initial positions: with a recipe target the
/// compiler's stitches on the surface) instead of the W-code. A diagnosis of whose miss it is, the
/// W-code's lengths or the model's (docs/predict.md, "The vests' maxima"), never a prediction.
enum class Rests {
  wcode,   ///< every rest from the W-code (the prediction)
  floats,  ///< warp segments across two rows or more that release in two of them or more (rest >= 1.5 s_h)
  warp,    ///< every warp segment, held (sewn) ones too
  weft,    ///< every weft segment, each row's @row length_mm their sum
  all,     ///< warp and weft
};

/// "wcode", "floats", "warp", "weft", "all".
const char* rests_name(Rests r);

/// `fabric` with the segments `which` names given their picks' distance at X (#nodes x 3, mm) as rest,
/// and each row's @row length_mm the sum of its weft rests when the weft is named. Rests::wcode:
/// `fabric` unchanged. Complexity O(segments).
Fabric rests_from(const Fabric& fabric, const Eigen::MatrixXd& X, Rests which);

/// `fabric` without its floats (warp segments across two rows or more that release in two of them or
/// more, Rests::floats' segments): as if they were clipped after weaving, which the W-code does not say
/// (docs/predict.md, "The vests' maxima": measured, not the default). Cells and nodes stay.
/// Complexity O(segments).
Fabric without_floats(const Fabric& fabric);

struct PredictOptions {
  LayOptions lay;
  double warn_strain_pct = 4.0;  ///< a warp's or row's mean |strain| above this is named
  bool free_shape = true;        ///< also solve without the form (the coarse free-shape figure)
  int free_max_iterations = 40;  ///< the free shape's cap (it relaxes slowly: a coarse figure)
  /// Coarse-to-fine start: lay the coarse fabric (coarsened, every other row and warp) on the form
  /// for this many iterations first and start the fine solve from its positions (prolongate);
  /// 0: the fine solve starts from X0 (docs/predict.md).
  int coarse_iterations = 0;
  /// A diagnosis: these rests from X0 instead of the W-code (rests_from); the figures are then not
  /// the W-code's, and to_json says so ("rests_from_start").
  Rests rests = Rests::wcode;
  /// Lay without_floats(fabric) (`weave predict --clip-floats`): measured, not the default; to_json
  /// says how many floats were left out ("floats_clipped").
  bool clip_floats = false;
};

/// Where the largest strain and the largest coverage miss sit, to locate them (docs/predict.md,
/// "The triple peak's edges"). Warps and rows 1-based, as in the W-code; 0 where there is none.
struct Worst {
  /// The most strained segment (the first of equals, in the fabric's order): a warp segment's two
  /// picks (rows from < to, one warp); a weft segment's row with the rope (its strain is the row's)
  /// from its first to its last pick, else the segment's column.
  Thread thread = Thread::warp;
  double strain_pct = 0;
  Node from, to;
  Eigen::Vector3d strain_near = Eigen::Vector3d::Zero();  ///< the laid midpoint of that segment, mm
  /// That segment's laid length and rest, mm (a weft segment with the rope: its row's laid total and
  /// rest total): laid < rest is a slack thread (a float the lay shortens), laid > rest a stretch.
  double strain_laid_mm = 0, strain_rest_mm = 0;
  /// The target sample (mesh vertex) farthest from the laid fabric, and the pick nearest to the
  /// fabric's point closest to it (the fabric's corner or edge it lacks beyond).
  double coverage_mm = 0;
  Eigen::Vector3d coverage_at = Eigen::Vector3d::Zero();
  Node coverage_pick;
  double coverage_pick_mm = 0;  ///< from the sample to that pick, mm
};

struct Prediction {
  Figures strain_pct;         ///< |strain| of every warp and weft segment with rest > 0, in %
  Figures warp_strain_pct, weft_strain_pct;  ///< weft: with the rope (Weights::weft_rope), its row's |laid / rest - 1| for every segment
  Figures weft_share_pct;     ///< with the rope: each weft segment against its share of the row's laid rope, |l / (rest x laid / L) - 1|, % (a slide: not in strain_pct)
  Figures shear_deg;          ///< per cell: |90 deg - angle between its warp and weft sides|, mean of its corners
  Figures coverage_mm;        ///< target samples (mesh vertices) to the laid fabric
  double within_1mm = 0;      ///< share of the target's area within 1 mm of the fabric (0..1)
  Figures free_mm;            ///< free shape's nodes to the form after a rigid alignment (reflections allowed)
  double target_area_mm2 = 0, rest_area_mm2 = 0, laid_area_mm2 = 0;
  double missing_area_mm2 = 0;  ///< target area farther than one stitch width from the fabric
  double off_form_area_mm2 = 0; ///< laid area of the cells whose centre is more than 1 mm off the form
  double compressed_area_mm2 = 0;  ///< sum over the other cells of max(0, rest - laid area)
  double overlap_area_mm2 = 0;  ///< laid area on the form beyond the target area it covers (fabric folded over itself)
  double excess_area_mm2 = 0;   ///< fabric the form has no room for: off_form + overlap + compressed
  double sewn_gap_max_mm = 0;   ///< the longest distance between two picks the W-code sews together (held)
  std::vector<double> warp_strain;  ///< per warp (index warp - 1): mean |strain| of its segments, %
  std::vector<double> row_strain;   ///< per row (index row - 1): mean |weft strain|, %
  std::vector<Warning> warnings;
  int nodes = 0, segments = 0, iterations = 0, free_iterations = 0;
  bool settled = false;  ///< the lay on the form met its stopping rule before its cap (Laid::settled)
  double energy = 0;  ///< the lay's energy on the form at its last iterate (LayOptions: how far it went)
  Rests rests = Rests::wcode;  ///< PredictOptions::rests: which rests were the start's, not the W-code's
  int floats_clipped = -1;     ///< with PredictOptions::clip_floats: the floats left out, else -1
  Eigen::MatrixXd laid;          ///< #nodes x 3, mm
  std::vector<double> node_strain;  ///< per node: largest |strain| of its segments, % (for colours)
  std::vector<double> target_distance_mm;  ///< per target vertex: its distance to the laid fabric, mm (-1: no area; empty: no fabric)
  Worst worst;
};

/// A known position of a pick (the compiler's stitch mesh): initial positions only.
struct NodeSample {
  int row = 0, warp = 0;
  Eigen::Vector3d p;
};

/// Initial positions from samples: each node the mean of its samples; nodes without one are
/// interpolated along their warp (linearly in the row), extrapolated past its ends, and a warp
/// without any sample takes its nearest sampled neighbour's in the same row shifted by s_w.
/// Precondition: samples is not empty.
Eigen::MatrixXd initial_from_samples(const Fabric& fabric, const std::vector<NodeSample>& samples);

/// Initial positions without the compiler: the knitting-map grid (warp j at (j - 1) s_w, row
/// r at (r - 1) s_h), its longer side along the form's longest principal axis, centred on the
/// form's centroid and moved onto it by closest points. Coarse.
Eigen::MatrixXd initial_on_form(const Fabric& fabric, const geom::Mesh& target);

/// Lays `fabric` onto `target` from X0 (FabricSolver), measures it, solves the free shape
/// when asked, and names the warps and rows over the threshold. Precondition: target has faces;
/// throws diag::UserError when none of them has a positive area.
Prediction predict(const Fabric& fabric, const geom::Mesh& target, const Eigen::MatrixXd& X0,
                   const PredictOptions& options = {});

/// `{"strain_pct": {...}, "coverage_mm": {...}, "free_mm": {...}, "warnings": [...], ...}` (docs/predict.md).
nlohmann::ordered_json to_json(const Prediction& p);

/// The laid fabric as ASCII PLY: its nodes, one quad per cell, vertices coloured by strain
/// (blue 0 % .. red >= 2 x threshold).
std::string predicted_ply(const Fabric& fabric, const Prediction& p, double warn_strain_pct = 4.0);

}  // namespace weave::predict
