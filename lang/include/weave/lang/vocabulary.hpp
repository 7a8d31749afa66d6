// The words a recipe may use, as the analyser knows them: block keys, units, import resolution (for tools such as the language server).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace weave::lang {

/// A unit a quantity may be written in, and its factor to the base unit of its quantity.
struct UnitInfo {
  std::string_view name;      ///< as written after a number (`cm`)
  std::string_view quantity;  ///< length, angle, time, resistance
  std::string_view base;      ///< mm, deg, ms, ohm_per_m
  double factor = 1;          ///< value in `base` of 1 `name`
};

/// Every unit the analyser accepts (the one table it reads too).
const std::vector<UnitInfo>& units();
/// The unit named `name`, or nullptr.
const UnitInfo* find_unit_info(std::string_view name);

/// The assignment keys of a piece, a material and a machine block, in the analyser's order.
const std::vector<std::string>& piece_keys();
const std::vector<std::string>& material_keys();
const std::vector<std::string>& machine_keys();

/// Whether `import "what"` names a standard module (no `/` and no `.weave` ending) rather than a file.
bool is_standard_module(const std::string& what);

/// The file `import "what"` in `importer` names: a standard module (no `/` and no `.weave`
/// ending) in `stdlib`, else a path relative to the importer's folder. Not checked to exist.
std::string import_file(const std::string& importer, const std::string& what, const std::string& stdlib);

}  // namespace weave::lang
