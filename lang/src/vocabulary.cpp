// The analyser's vocabulary as public tables: units from kUnits, block keys, import resolution.
#include "weave/lang/vocabulary.hpp"

#include "analyzer.hpp"

namespace weave::lang {

const std::vector<UnitInfo>& units() {
  static const std::vector<UnitInfo> table = [] {
    std::vector<UnitInfo> out;
    for (const auto& u : analysis::kUnits) {
      const std::string_view quantity = u.dim == analysis::Dim::length  ? "length"
                                        : u.dim == analysis::Dim::angle ? "angle"
                                        : u.dim == analysis::Dim::time  ? "time"
                                                                        : "resistance";
      out.push_back({u.name, quantity, analysis::dim_example(u.dim), u.factor});
    }
    return out;
  }();
  return table;
}

const UnitInfo* find_unit_info(std::string_view name) {
  for (const auto& u : units())
    if (u.name == name) return &u;
  return nullptr;
}

const std::vector<std::string>& piece_keys() {
  static const std::vector<std::string> keys{"surface", "knitmap", "source", "stitch", "darts", "warp", "weft", "machine"};
  return keys;
}

const std::vector<std::string>& material_keys() {
  static const std::vector<std::string> keys{"description", "diameter", "color", "stiff", "tolerates_uturn", "resistance", "uses"};
  return keys;
}

const std::vector<std::string>& machine_keys() {
  static const std::vector<std::string> keys{
      "description", "warps", "reed_pitch", "stitch_height_min", "stitch_height_max", "max_rows", "time_init", "time_lift",
      "time_release_per_mm", "time_shuttle", "time_beat", "time_end", "time_inlay"};
  return keys;
}

bool is_standard_module(const std::string& what) {
  return what.find('/') == std::string::npos && !(what.size() > 6 && what.ends_with(".weave"));
}

std::string import_file(const std::string& importer, const std::string& what, const std::string& stdlib) {
  namespace fs = std::filesystem;
  if (is_standard_module(what)) return (fs::path(stdlib) / (what + ".weave")).string();
  return (fs::path(importer).parent_path() / what).lexically_normal().string();
}

}  // namespace weave::lang
