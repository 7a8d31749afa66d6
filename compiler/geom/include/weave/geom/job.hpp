// The geometry job: what the recipe front end hands to the surface pipeline (plain data, no CGAL).
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/surfaces.hpp"

namespace weave::geom {

using Point3 = std::array<double, 3>;  ///< millimetres in the surface's own frame (after units and scale)

/// The built-in surfaces are the catalogue's (weave/lang/surfaces.hpp): one table for the front end and the geometry.
using lang::SurfaceKind;

/// The surface of one piece. Parametric surfaces take their parameters from
/// `params` in millimetres (lengths) or degrees (angles), named and ranged by the surface
/// catalogue (lang::surface_info).
struct SurfaceSpec {
  SurfaceKind kind = SurfaceKind::mesh_file;
  std::string path;      ///< mesh_file: path as the compiler should open it (already resolved)
  double mm_per_unit = 1.0;  ///< mesh_file: units times scale
  std::map<std::string, double> params;
  diag::Location where;  ///< the `surface = ...` in the recipe, for diagnostics
};

enum class SourceKind { plane, polyline, boundary, point, automatic };

/// The candidate families `source = auto` may choose from (a bit set).
enum SourceFamily : unsigned { family_planes = 1, family_boundary = 2, family_points = 4, family_all = 7 };

/// The geodesic source. plane: `normal` (unitless) and `point`; polyline: `points`
/// (snapped onto the surface, joined by geodesics); boundary: the boundary arc from
/// points[0] to points[1]; point: points[0]. Distance is signed for curve sources,
/// positive on the side `normal` points to (plane). automatic: the compiler chooses one of the
/// `families` (see choose_source.hpp).
/// The machine's bounds a `source = auto` candidate must meet to be chosen (0: no bound). The
/// compile pipeline fills them from the recipe's machine; they rank candidates and never raise an
/// error themselves: the pipeline's "fit to the machine" stage still checks the chosen piece.
struct MachineBounds {
  int warps = 0;  ///< warp threads
  int rows = 0;   ///< weft rows
};

struct SourceSpec {
  SourceKind kind = SourceKind::plane;
  unsigned families = family_all;  ///< automatic only
  MachineBounds bounds;            ///< automatic only
  Point3 normal{1, 0, 0};
  Point3 point{0, 0, 0};
  std::vector<Point3> points;
  diag::Location where;
};

/// An explicit dart: a cut from `from` to the nearest boundary point, or to `to`.
struct DartSpec {
  Point3 from{};
  Point3 to{};
  bool to_boundary = true;
  diag::Location where;
};

/// A surface measured before the geometry runs: what the job will cost.
struct SurfaceMeasure {
  Point3 size_mm{};          ///< the bounding box's sides
  double area_mm2 = 0;
  double edge_mm = 0;        ///< the triangle edge the field will be solved at
  double field_faces = 0;    ///< about how many triangles that is (area over an equilateral triangle's)
  bool mesh_file = false;    ///< measured on the file's mesh (after repair), else on a coarse parametric mesh
};

struct SurfaceJob {
  std::string piece;
  SurfaceSpec surface;
  SourceSpec source;
  bool auto_darts = false;
  std::vector<DartSpec> darts;
  double stitch_width_mm = 2.0;   ///< s_w, the reed pitch
  double stitch_height_mm = 1.0;  ///< s_h
  /// The machine's largest stitch height (`stitch_height_max`, mm): a float releases at most that
  /// over s_h stitch heights a row (compiler::float_releases_per_row). None (no machine): one a row.
  std::optional<double> stitch_height_max_mm;
  std::string debug_dir;          ///< when set: field PLY, isocurves OBJ, stitch mesh PLY go here
  std::string dump_after;         ///< pass name whose result is dumped to debug_dir ("" = none)
  /// When set: called before the surface is meshed at the stitch scale (a parametric surface,
  /// measured on a coarse mesh) or right after a mesh file is read and repaired, before any other
  /// pass. The compile pipeline's "fit to the machine" stage refuses there a job too large to
  /// make or to hold in memory (it may throw diag::UserError) and adds notes (a mesh's size).
  std::function<void(const SurfaceMeasure&, std::vector<diag::Diagnostic>& notes)> before_geometry;
  /// When set: called by darts = auto after each round's darts are cut, before the field is solved
  /// again on the cut surface, with the automatic darts cut so far (a later round only adds). `source
  /// = auto` stops there a finalist whose darts alone cost more than another's exact score (it may throw).
  std::function<void(int darts)> after_dart_round;
};

struct PassTiming {
  std::string pass;
  double ms = 0;
};

}  // namespace weave::geom
