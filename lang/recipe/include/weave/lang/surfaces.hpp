// The surface catalogue: the one table of built-in surfaces (name, kind, parameters, extent), read by
// the analyzer (kinds, the prelude's declarations, the row estimate) and by the geometry (parameter
// ranges). Plain data, no CGAL.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace weave::lang {

enum class SurfaceKind { mesh_file, hemisphere, cap, cylinder, plate, saddle, triple_peak };

/// One parameter of a built-in surface, as the prelude declares it (`name: type [= default]`).
/// Lengths are in mm, angles in degrees; the analyzer checks the prelude's declaration (names,
/// types, defaults) against this entry. A parametric surface accepts min < v <= max (min <= v
/// when min_open is false).
struct SurfaceParam {
  std::string_view name;
  std::string_view type;  ///< the prelude's type: length, angle, number, unit, string
  bool has_default = false;
  double fallback = 0;  ///< the default of a length (mm), angle (degrees) or number; the prelude spells it too
  double min = 0;
  double max = 0;
  bool min_open = true;
};

struct SurfaceInfo {
  std::string_view name;  ///< the recipe's function name (`hemisphere`, `mesh`)
  SurfaceKind kind;
  std::vector<SurfaceParam> params;
  /// The longest path along the surface in mm from its parameters (mm, degrees), for the row
  /// estimate; nullptr for a mesh file, whose extent is known once it is read.
  double (*extent)(const std::map<std::string, double>& params) = nullptr;
};

/// Every built-in surface, in declaration order of the prelude.
const std::vector<SurfaceInfo>& surface_catalogue();
/// The entry named `name`, or nullptr.
const SurfaceInfo* find_surface(std::string_view name);
/// The entry of `kind` (every kind has one).
const SurfaceInfo& surface_info(SurfaceKind kind);
/// The names of the catalogue, for suggestions.
std::vector<std::string> surface_names();

/// The extension of a mesh path, lower case, without the dot ("" when the file name has none).
std::string mesh_extension(const std::string& path);
/// Why `path` cannot be a mesh file, before it is parsed ("" when it may be one): what
/// diag::input_problem says (a folder, a device such as /dev/null, a name too long), no or an
/// unknown extension (not .obj .off .ply .stl), it does not exist, or it is empty. The front end (at the recipe's `mesh(...)` argument) and
/// geom's read_mesh_file both ask it, so both say the same.
std::string mesh_file_problem(const std::string& path);

}  // namespace weave::lang
