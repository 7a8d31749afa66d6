// The recipe analyser's state and passes, shared by the analyze_*.cpp files (one per seam: imports, units, definitions, built-ins, pieces).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <fmt/core.h>
#include "diag_names.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/lang/parse.hpp"
#include "weave/lang/vocabulary.hpp"
#include "weave/diag/suggest.hpp"

namespace weave::lang {

namespace fs = std::filesystem;

/// Internals of analyze.cpp and its parts; not part of weave::lang's interface.
namespace analysis {


using ast::Pos;
using ast::Value;
using VK = ast::Value::Kind;

struct Unit {
  SourcePtr src;
  std::shared_ptr<const ast::File> file;  ///< shared: the stdlib's trees are parsed once a process
  bool stdlib = false;
  bool main = false;
};

enum class Dim { length, angle, time, resistance };
struct UnitSpec {
  const char* name;
  Dim dim;
  double factor;  // to mm, degrees, ms, ohm/m
};
inline constexpr UnitSpec kUnits[] = {
    {"mm", Dim::length, 1.0},      {"cm", Dim::length, 10.0},       {"m", Dim::length, 1000.0},
    {"deg", Dim::angle, 1.0},      {"rad", Dim::angle, 180.0 / M_PI}, {"ms", Dim::time, 1.0},
    {"s", Dim::time, 1000.0},      {"min", Dim::time, 60000.0},     {"ohm_per_m", Dim::resistance, 1.0},
};
inline const char* dim_name(Dim d) {
  switch (d) {
    case Dim::length: return "a length";
    case Dim::angle: return "an angle";
    case Dim::time: return "a time";
    case Dim::resistance: return "a resistance per metre";
  }
  return "";
}
inline const char* dim_units(Dim d) {
  switch (d) {
    case Dim::length: return "mm, cm or m";
    case Dim::angle: return "deg or rad";
    case Dim::time: return "ms, s or min";
    case Dim::resistance: return "ohm_per_m";
  }
  return "";
}
inline const char* dim_example(Dim d) {
  switch (d) {
    case Dim::length: return "mm";
    case Dim::angle: return "deg";
    case Dim::time: return "ms";
    case Dim::resistance: return "ohm_per_m";
  }
  return "";
}
inline const UnitSpec* find_unit(const std::string& name) {
  for (const auto& u : kUnits)
    if (name == u.name) return &u;
  return nullptr;
}
inline std::vector<std::string> unit_names(Dim d) {
  std::vector<std::string> out;
  for (const auto& u : kUnits)
    if (u.dim == d) out.push_back(u.name);
  return out;
}

inline std::string show(const Value& v) {
  switch (v.kind) {
    case VK::number: return v.text + (v.unit.empty() ? "" : " " + v.unit);
    case VK::string: return "\"" + v.text + "\"";
    case VK::name: return v.text;
    case VK::list: return "[...]";
    case VK::call: return v.text + "(...)";
    case VK::pair: return show(v.items[0]) + " by " + show(v.items[1]);
  }
  return "";
}
inline const char* kind_name(const Value& v) {
  switch (v.kind) {
    case VK::number: return "a number";
    case VK::string: return "a string";
    case VK::name: return "a name";
    case VK::list: return "a list";
    case VK::call: return "a call";
    case VK::pair: return "a `by` pair";
  }
  return "";
}

/// Bound on recursion through user input (import chains).
constexpr std::size_t kMaxImportDepth = 64;

/// Raised inside one statement's evaluation after its error was recorded.
struct Reported {};

/// A built-in function declared in the stdlib (`builtin surface hemisphere(radius: length)`).
struct Builtin {
  std::string kind;  // surface / source
  const ast::Decl* decl = nullptr;
  const Unit* unit = nullptr;
};

/// The geodesic sources the compiler can make (a `builtin source` must name one).
const std::vector<std::string>& source_names();

struct Analyzer {
  LoadOptions options;
  std::string stdlib;
  Diagnostics diags;
  std::vector<std::unique_ptr<Unit>> units;
  std::map<std::string, Unit*> by_path;  // canonical path -> unit

  Recipe recipe;
  std::map<std::string, std::pair<const ast::Decl*, const Unit*>> material_decls, machine_decls;
  std::map<std::string, Builtin> builtins;
  std::set<std::string> used_materials;

  // ---- diagnostics ---------------------------------------------------------
  Location loc(const Unit& u, Pos p) const { return Location{u.src->path(), p.line, p.column}; }
  void error(const Unit& u, Pos p, std::string msg) { diags.error(*u.src, p.line, p.column, std::move(msg)); }
  void warning(const Unit& u, Pos p, std::string msg) { diags.warning(*u.src, p.line, p.column, std::move(msg)); }
  void note(const Unit& u, Pos p, std::string msg) {
    diags.add(Diagnostic::at(Severity::note, *u.src, p.line, p.column, std::move(msg)));
  }
  [[noreturn]] void fail(const Unit& u, Pos p, std::string msg) {
    error(u, p, std::move(msg));
    throw Reported{};
  }
  /// "unknown key `K` in a KIND" with a near name, where the key belongs, or the keys there are.
  static std::string unknown_key(const std::string& key, const std::vector<std::string>& known, const char* where_kind);
  static std::string suggestion(const std::string& word, const std::vector<std::string>& names) {
    auto s = did_you_mean(word, names);
    return s.empty() ? std::string() : fmt::format("; did you mean `{}`?", s);
  }
  template <typename Map>
  static std::vector<std::string> keys_of(const Map& m) {
    std::vector<std::string> out;
    for (const auto& [k, v] : m) out.push_back(k);
    return out;
  }

  static std::string too_large(const std::string& digits) {
    return fmt::format("`{}` is too large for a warp or row number (at most {})", digits, kMaxIndex);
  }

  // ---- loading and imports ---------------------------------------------------
  Unit* load(const std::string& display, std::string canonical, std::shared_ptr<const SourceFile> src, bool is_stdlib,
             std::vector<std::string>& stack);

  void import(const Unit& from, const ast::Decl& d, std::vector<std::string>& stack);

  void load_all(const std::string& name, std::shared_ptr<const SourceFile> main_src);

  // ---- value conversion --------------------------------------------------------
  double quantity(const Unit& u, const Value& v, Dim dim);
  double length(const Unit& u, const Value& v) { return quantity(u, v, Dim::length); }
  double positive_length(const Unit& u, const Value& v, const char* what);
  double plain_number(const Unit& u, const Value& v);
  long long integer(const Unit& u, const Value& v, long long lo, long long hi, const char* what);
  std::string string_value(const Unit& u, const Value& v, const char* what);
  std::string name_value(const Unit& u, const Value& v, const char* what) {
    if (v.kind != VK::name) fail(u, v.pos, fmt::format("expected {} (a name), found {} `{}`", what, kind_name(v), show(v)));
    return v.text;
  }
  bool boolean(const Unit& u, const Value& v) {
    if (v.kind == VK::name && (v.text == "true" || v.text == "false")) return v.text == "true";
    fail(u, v.pos, fmt::format("expected `true` or `false`, found `{}`", show(v)));
  }
  Vec3 triple(const Unit& u, const Value& v, const char* what, bool unitless);
  Vec3 direction(const Unit& u, const Value& v, const char* what);

  // ---- blocks of key = value -------------------------------------------------
  /// Checks the block's assignments against `known` keys (did you mean, duplicates)
  /// and calls `apply` for each; an error in one statement does not stop the others.
  /// Returns how many keys were unknown.
  int each_assignment(const Unit& u, const ast::Decl& d, const std::vector<std::string>& known,
                      const std::function<void(const ast::Statement&)>& apply, const char* where_kind);

  // ---- declarations ---------------------------------------------------------------
  void collect();

  // Derivation: a material or machine is evaluated after its base. Chains are walked
  // iteratively (any length, no recursion); a cycle or an unknown base is reported once,
  // and whatever derives from a failed definition fails silently.
  using DeclTable = std::map<std::string, std::pair<const ast::Decl*, const Unit*>>;
  std::set<std::string> failed_materials, failed_machines;

  /// The names to evaluate for `name`, leaf first, down to a root or to a resolved base;
  /// empty when the chain cannot be resolved (after reporting why, once).
  template <typename Resolved>
  std::vector<std::string> chain_of(const DeclTable& decls, const Resolved& resolved, std::set<std::string>& failed,
                                    const std::string& name, const char* what, const std::string& hint) {
    std::vector<std::string> chain;
    std::set<std::string> seen;
    auto give_up = [&] {
      failed.insert(chain.begin(), chain.end());
      return std::vector<std::string>{};
    };
    std::string cur = name;
    while (!resolved.count(cur)) {
      if (failed.count(cur)) return give_up();
      auto it = decls.find(cur);
      if (it == decls.end()) {
        if (!chain.empty()) {
          const auto& [d, u] = decls.at(chain.back());
          error(*u, d->base_pos, fmt::format("unknown {} `{}`{}{}", what, cur, suggestion(cur, keys_of(decls)), hint));
        }
        return give_up();
      }
      if (!seen.insert(cur).second) {
        const auto& [d, u] = decls.at(chain.back());
        error(*u, d->base_pos, fmt::format("{} `{}` derives from itself (through `{}`)", what, cur, chain.back()));
        return give_up();
      }
      chain.push_back(cur);
      if (it->second.first->base.empty()) break;
      cur = it->second.first->base;
    }
    return chain;
  }

  bool resolve_material(const std::string& name);

  void evaluate_material(const std::string& name);

  std::string material_hint() const {
    return material_decls.empty() ? " (no materials are defined: add `import \"materials\"`?)" : "";
  }

  bool resolve_machine(const std::string& name);

  void evaluate_machine(const std::string& name);

  void resolve_definitions();

  // ---- calls to built-ins ---------------------------------------------------------
  /// Binds a call's arguments to the built-in's parameters (defaults filled in).
  std::map<std::string, const Value*> bind(const Unit& u, const Value& call, const Builtin& b);

  const Unit& unit_of(const Value* v, const Builtin& b, const Unit& u, const Value& call) const;

  const Builtin& builtin(const Unit& u, const Value& v, const char* kind, const char* example);

  Surface surface(const Unit& u, const Value& v);

  Source source(const Unit& u, const Value& v);

  /// `auto` or `auto(planes, boundary, points)`: the compiler chooses the source.
  Source auto_source(const Unit& u, const Value& v);

  /// Throws diag::InternalError when a `builtin surface` declaration differs from the catalogue.
  void check_surface_declaration(const std::string& name, const Builtin& b);

  // ---- pieces ---------------------------------------------------------------------
  const Material& material_ref(const Unit& u, const std::string& name, Pos pos, Role role);

  /// Rough number of rows a parametric surface needs, from the catalogue's extent (0 for a mesh).
  static double estimated_rows(const Surface& s, double height_mm);

  void piece(const Unit& u, const ast::Decl& d);

  void analyse();
};

}  // namespace analysis
}  // namespace weave::lang
