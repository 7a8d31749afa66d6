// The typed recipe: machines, materials and pieces after names, units and ranges are checked.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/surfaces.hpp"

namespace weave::lang {

/// Where a thread may go. The weft U-turns at every row end; an in-lay is laid straight
/// between two rows by the operator.
enum class Role { warp, weft, inlay };
const char* role_name(Role r);

struct Material {
  std::string name;
  std::string base;         ///< "" when not derived
  std::string description;
  double diameter_mm = 0.5;
  std::string color = "#808080";  ///< #rrggbb
  bool stiff = false;             ///< high bending stiffness
  bool tolerates_uturn = true;    ///< survives the weft's U-turn at each row end
  std::optional<double> resistance_ohm_per_m;
  std::vector<Role> uses{Role::warp, Role::weft, Role::inlay};
  diag::Location where;
  bool from_stdlib = false;

  bool allows(Role r) const;
};

/// Duration of each motion (milliseconds), the same model as the runtime's hal::Profile:
/// a row is B (lift) + C (release, proportional to the stitch height) + D (shuttle,
/// including the weft tightening, then the beat-up: reed, limiters, blade, clamp).
struct MachineTimings {
  double init_ms = 0;             ///< A: reset and home
  double lift_ms = 0;             ///< B: jacquard platform down, solenoids, platform up
  double release_ms_per_mm = 0;   ///< C: warp beams, per mm of stitch height
  double shuttle_ms = 0;          ///< D: shuttle travel with weft rotation and tightening
  double beat_ms = 0;             ///< D: reed, limiters, blade and clamp push the row home
  double end_ms = 0;              ///< E: park
  double inlay_ms = 0;            ///< operator pause for one in-lay
  double row_ms(double stitch_height_mm) const {
    return lift_ms + release_ms_per_mm * stitch_height_mm + shuttle_ms + beat_ms;
  }
};

struct Machine {
  std::string name;
  std::string base;
  std::string description;
  int warps = 100;                 ///< warp beams (threads) available
  double reed_pitch_mm = 2.0;      ///< fixed stitch width s_w
  double stitch_height_min_mm = 0.5;
  double stitch_height_max_mm = 4.0;
  int max_rows = 4000;             ///< longest job the machine (and weave) accepts
  MachineTimings timings;
  diag::Location where;
};

/// `warp[...] = material`, kept unresolved until the warp count is known.
struct WarpSelector {
  enum class Kind { every, list };
  Kind kind = Kind::list;
  int every = 0;
  std::string from = "center";  ///< center, left, right
  std::vector<std::pair<int, int>> ranges;  ///< inclusive, 1-based
  std::vector<diag::Location> range_where;        ///< where each range's last number is written
  std::string material;
  diag::Location where;
};

struct Inlay {
  std::string material;
  /// Weft rows (the weaving map's rows, `@row index=` in the W-code, 1 = the first woven);
  /// the in-lay goes in between row R and row R + 1, so R runs from 1 to the piece's
  /// weft rows minus one (checked once the map is known).
  std::vector<int> after_rows;
  std::vector<diag::Location> row_where;  ///< where each of after_rows is written (parallel)
  diag::Location where;
};

enum class SourceKind { plane, polyline, boundary, point, automatic };
using Vec3 = std::array<double, 3>;

struct Surface {
  SurfaceKind kind = SurfaceKind::mesh_file;
  std::string function;      ///< as written (`hemisphere`, `mesh`)
  std::string path;          ///< mesh_file: resolved against the recipe's folder
  double mm_per_unit = 1.0;  ///< mesh_file: units x scale
  std::string units = "mm";  ///< mesh_file: the `units` as written (for messages)
  double scale = 1.0;        ///< mesh_file: the `scale` as written
  std::map<std::string, double> params;  ///< mm or degrees
  diag::Location where;
};

struct Source {
  SourceKind kind = SourceKind::plane;
  /// automatic: the candidate families allowed, a set of "planes", "boundary", "points"
  /// (`source = auto` allows all three).
  std::vector<std::string> families;
  Vec3 normal{1, 0, 0};
  Vec3 point{0, 0, 0};
  std::vector<Vec3> points;
  diag::Location where;
};

struct Dart {
  Vec3 from{};
  Vec3 to{};
  bool to_boundary = true;
  diag::Location where;
};

struct Piece {
  std::string name;
  diag::Location where;
  std::string machine;   ///< resolved machine name
  std::optional<Surface> surface;
  std::string knitmap;   ///< resolved chart path (when no surface)
  diag::Location knitmap_where;
  Source source;
  bool auto_darts = false;
  std::vector<Dart> darts;
  double stitch_width_mm = 0;
  double stitch_height_mm = 0;
  diag::Location stitch_where;
  diag::Location stitch_height_where;  ///< the HEIGHT of `stitch = WIDTH by HEIGHT`
  std::string warp;      ///< default warp material
  std::vector<WarpSelector> warp_selectors;
  std::string weft;
  diag::Location weft_where;
  std::vector<Inlay> inlays;
};

/// A whole analysed recipe with everything it imported.
struct Recipe {
  std::string path;
  std::map<std::string, Material> materials;
  std::map<std::string, Machine> machines;
  std::string selected_machine;  ///< `machine NAME` in the main file, else "prototype"
  std::vector<Piece> pieces;     ///< in source order (main file only)
  diag::Diagnostics warnings;
  std::vector<std::string> files;  ///< every file read, main file first
  /// The text of every file the front end loaded (as read), so later stages' diagnostics
  /// that point into them can show the source line and caret (see with_snippets).
  std::vector<diag::SourcePtr> sources;

  const Material& material(const std::string& name) const;
  const Machine& machine_of(const Piece& p) const;
  const Piece* find_piece(const std::string& name) const;
};

/// The material of each warp thread (index 0 = warp 1) once the count is known:
/// the piece's `warp`, then each selector in order. `center` is the warp index
/// (1-based) that lies on the source. Throws UserError, located at the selector,
/// when a selector names a warp beyond `count`.
std::vector<std::string> assign_warp_materials(const Piece& piece, int count, int center);

}  // namespace weave::lang
