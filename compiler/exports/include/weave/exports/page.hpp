// The piece's page: one self-contained HTML file with a 3D view of the stitch mesh, the maps, the warp lengths and a summary.
#pragma once

#include <array>

#include <optional>
#include <string>
#include <vector>

#include "weave/exports/draft.hpp"
#include "weave/wcode/knit_map.hpp"
#include "weave/wcode/map_image.hpp"
#include "weave/wcode/strain_plot.hpp"

namespace weave::exports {

/// A stitch mesh to show, in mm: polygons (3 or more vertices, counter-clockwise seen from
/// the surface's outside) each woven in one pick, and the warp threads as polylines.
struct Mesh3d {
  std::vector<double> positions;  ///< x, y, z per vertex
  struct Face {
    std::vector<int> vertices;
    int pick = 0;  ///< the W-code row that weaves it (knitting-map row i is pick i + 1)
  };
  std::vector<Face> faces;
  struct WarpLine {
    int warp = 0;  ///< 1-based
    std::vector<int> vertices;
  };
  std::vector<WarpLine> warp_lines;  ///< a warp may have several pieces (gaps off the surface)
  /// Per vertex: the warp (1-based) it lies on, 0 when none; empty = unknown. The page's hover
  /// names the row and the warp of the stitch under the pointer from it.
  std::vector<int> vertex_warp;
  bool on_surface = false;           ///< the surface pipeline's mesh (else woven_layout)
  int step = 1;                      ///< every step-th warp and pick (row) drawn (woven_layout, thin_for_page)
  int vertex_count() const { return static_cast<int>(positions.size() / 3); }
};

/// The cloth as the W-code weaves it, laid flat: warp j at x = (j - 1) s_w, the weft of
/// pick p crossing it at y = (releases of warp j in picks 1..p) s_h, so a held warp makes
/// the wedge of a short row. One quad per warp pair and pick that has area. s_w, s_h from
/// @stitch (else the machine pitch, else 2 mm; else 1 mm). For W-code without a surface.
/// With the knitting map the W-code was made from (its weaving map is d.weaving_map()),
/// only the quads of its stitches are kept (knitting row i is pick i + 1, column j lies
/// between warps j and j + 1), so the layout has the chart's outline. A job of more than
/// `max_cells` warps x picks is drawn with every step-th warp and pick (and the last ones),
/// step the smallest that fits (Mesh3d::step). O(warps x picks).
Mesh3d woven_layout(const Draft& d, const wcode::KnitMap* knit = nullptr, int max_cells = 250000);

/// The most faces a page's surface mesh shows: about 4 MB of page data (a stitch face costs
/// about 90 bytes of JSON with its share of vertices and warp lines).
inline constexpr int kPageMaxFaces = 40000;

/// `m` (a surface's stitch mesh) with at most about `max_faces` faces, so that the page stays a
/// few MB and opens in seconds: the faces of every step-th pick, the warp lines of every
/// step-th warp (each with every step-th vertex and its last), vertices no longer used
/// dropped; step (Mesh3d::step) the smallest that fits. `m` itself when it fits. O(size of m).
Mesh3d thin_for_page(Mesh3d m, int max_faces = kPageMaxFaces);

/// One warp for the length plot, in mm.
struct WarpLength {
  int warp = 0;                       ///< 1-based
  std::optional<double> surface_mm;   ///< its isocurve's length on the surface (unknown for bare W-code)
  double woven_mm = 0;                ///< what the weaving map weaves of it
};

/// The map pictures' size on the page: the maps' usual 8 px cells, shrunk for large maps
/// so that a picture stays within 2400 px.
inline constexpr wcode::ImageOptions kPagePictures{8, 2400};

/// A plane source candidate that `source = auto` screened: its normal (any length, either sign:
/// n and -n cut the same warps) and screening score (lower is better; meaningless unless `fits`).
struct SourcePlane {
  std::array<double, 3> normal{};
  double total = 0;
  bool fits = true;
};

/// A dart's cut on the surface, in mm (the report's `darts.cuts`): drawn from its interior end
/// to the boundary along the stitch mesh, as a cut line with the sewing's stitches across it.
struct DartCut {
  std::array<double, 3> from{}, to{};
  bool automatic = false;
};

/// A fabric the shape prediction laid on the form (docs/predict.md), as the page draws it, in mm.
struct LaidFabric {
  std::vector<double> positions;   ///< x, y, z per node
  std::vector<int> quads;          ///< four node ids per cell
  std::vector<double> strain_pct;  ///< per node: the largest strain of its segments
  int step = 1;                    ///< the cells of every step-th row drawn (a large piece)
};

/// What the page shows of the prediction: the piece's fabric and the same piece woven flat, each
/// laid on the form and coloured by strain, the coverage histogram (the share of the form's
/// area by its distance to each fabric, as the paper's figure) and the figures side by side.
struct PredictionView {
  LaidFabric woven, flat;
  struct Bin {
    double from_mm = 0, to_mm = 0;  ///< the last bin's to_mm is infinite
    double woven_share = 0, flat_share = 0;
  };
  std::vector<Bin> coverage;
  std::vector<std::array<std::string, 3>> figures;  ///< what, the piece's, woven flat
  std::string verdict;
  wcode::StrainScale scale;
};

/// What the page shows. Empty pictures and lengths are said to be missing on the page
/// (lengths then default to releases x s_h per warp).
struct PageInput {
  Draft draft;
  Materials materials;
  Mesh3d mesh;
  std::string knit_map_png;     ///< PNG bytes of the knitting map, "" = not known
  std::string weaving_map_png;  ///< PNG bytes of the weaving map
  std::vector<WarpLength> lengths;
  std::optional<double> minutes;  ///< estimated weaving time
  std::string minutes_source;     ///< where the estimate comes from ("the compile report", "a dry run ...")
  std::string provenance;         ///< one line: what made the page
  /// `source = auto`: every plane it screened, and the normal and recipe text of the source it
  /// chose (a plane) — drawn over the sphere of directions. Empty: no such section.
  std::vector<SourcePlane> source_planes;
  std::optional<std::array<double, 3>> chosen_normal;
  std::string chosen_source;
  std::vector<DartCut> darts;
  std::optional<PredictionView> prediction;  ///< when the compile ran the prediction
  /// Without `prediction`: why there is none, said where it would be ("" = no such section).
  std::string no_prediction;
};

/// The HTML page: UTF-8, no external resource (a Content-Security-Policy forbids any),
/// three.js r111 and its OrbitControls from Debian's libjs-three inlined, the maps as
/// base64 PNG, the length plot as inline SVG, and with `source = auto` the screened planes over
/// the sphere of directions as inline SVG (an equal-area disk: each normal as a dot coloured by
/// its score, grey when it does not fit, the chosen plane ringed). The 3D view colours rows from cool (full) to
/// warm (short: Pick::shortness), alternating light and dark, in-lay rows magenta), warps by material, and draws
/// stiff (fibre) warps as tubes. Once drawn, the page sets #status data-status="ok" and
/// data-viewport="x,y,w,h" (the canvas in CSS pixels); on any script error data-status="error".
std::string write_page(const PageInput& in);

/// Writes `x` with three decimals at `p` (the page's coordinates): the same characters as
/// std::to_chars(p, end, x, std::chars_format::fixed, 3), quicker. Returns the end of the text,
/// or `end` when it does not fit (as to_chars).
char* fixed3(char* p, char* end, double x);

}  // namespace weave::exports
