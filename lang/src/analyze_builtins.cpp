// Analyzer: calls to the stdlib's built-in surfaces and sources, bound to their declared parameters.
#include "analyzer.hpp"

#include <algorithm>
#include <string_view>

namespace weave::lang::analysis {

std::map<std::string, const Value*> Analyzer::bind(const Unit& u, const Value& call, const Builtin& b) {
  std::map<std::string, const Value*> out;
  const auto& params = b.decl->params;
  std::vector<std::string> names;
  for (const auto& p : params) names.push_back(p.name);
  std::size_t next_positional = 0;
  bool named_seen = false;
  for (const auto& a : call.args) {
    std::string key = a.key;
    if (key.empty()) {
      if (named_seen) fail(u, a.value.pos, "a positional argument cannot follow a named one");
      if (next_positional >= params.size())
        fail(u, a.value.pos, fmt::format("`{}` takes {} argument{}", call.text, params.size(), params.size() == 1 ? "" : "s"));
      key = params[next_positional++].name;
    } else {
      named_seen = true;
      if (std::find(names.begin(), names.end(), key) == names.end())
        fail(u, a.key_pos, fmt::format("`{}` has no parameter `{}`{}", call.text, key, suggestion(key, names)));
    }
    if (out.count(key)) fail(u, a.key_pos, fmt::format("`{}` is given twice in `{}(...)`", key, call.text));
    out[key] = &a.value;
  }
  for (const auto& p : params)
    if (!out.count(p.name)) {
      if (!p.has_default)
        fail(u, call.pos, fmt::format("`{}` needs `{}` (a {}), e.g. `{}({} = ...)`", call.text, p.name, p.type, call.text, p.name));
      out[p.name] = &p.fallback;
    }
  return out;
}

const Unit& Analyzer::unit_of(const Value* v, const Builtin& b, const Unit& u, const Value& call) const {
  // A default value lives in the stdlib file that declared it.
  for (const auto& a : call.args)
    if (&a.value == v) return u;
  return *b.unit;
}

const Builtin& Analyzer::builtin(const Unit& u, const Value& v, const char* kind, const char* example) {
  if (v.kind != VK::call)
    fail(u, v.pos, fmt::format("expected a {} such as `{}`, found {} `{}`", kind, example, kind_name(v), show(v)));
  auto it = builtins.find(v.text);
  if (it == builtins.end() || it->second.kind != kind) {
    std::vector<std::string> names;
    for (const auto& [n, b] : builtins)
      if (b.kind == kind) names.push_back(n);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    fail(u, v.pos, fmt::format("unknown {} `{}`{}{}", kind, v.text, suggestion(v.text, names),
                               list.empty() ? "" : " (the " + std::string(kind) + "s are " + list + ")"));
  }
  // A declaration the compiler cannot make is refused where it is declared; its uses stop here.
  const bool makeable = std::string_view(kind) == "surface"
                            ? find_surface(v.text) != nullptr
                            : std::find(source_names().begin(), source_names().end(), v.text) != source_names().end();
  if (!makeable)
    fail(u, v.pos, fmt::format("the compiler has no built-in {} `{}`: its `builtin {}` declaration is refused", kind,
                               v.text, kind));
  return it->second;
}

Surface Analyzer::surface(const Unit& u, const Value& v) {
  const Builtin& b = builtin(u, v, "surface", "hemisphere(radius = 46 mm)");
  auto args = bind(u, v, b);
  Surface s;
  s.function = v.text;
  s.where = loc(u, v.pos);
  const SurfaceInfo* info = find_surface(v.text);
  WEAVE_ASSERT(info, "built-in surface missing from the catalogue (checked in builtin())");
  s.kind = info->kind;
  double scale = 1, unit_mm = 1;
  for (const auto& p : b.decl->params) {
    const Value* a = args.at(p.name);
    const Unit& au = unit_of(a, b, u, v);
    if (p.type == "length") s.params[p.name] = positive_length(au, *a, ("`" + p.name + "`").c_str());
    else if (p.type == "angle") {
      double deg = quantity(au, *a, Dim::angle);
      if (!(deg > 0 && deg <= 360)) fail(au, a->pos, fmt::format("`{}` must be between 0 and 360 deg (found {})", p.name, show(*a)));
      s.params[p.name] = deg;
    } else if (p.type == "number") {
      double x = plain_number(au, *a);
      if (p.name == "scale" && !(x > 0)) fail(au, a->pos, "`scale` must be greater than 0");
      if (p.name == "scale") scale = x;
      else s.params[p.name] = x;
    } else if (p.type == "unit") {
      std::string n = name_value(au, *a, "a length unit (mm, cm or m)");
      const UnitSpec* spec = find_unit(n);
      if (!spec || spec->dim != Dim::length)
        fail(au, a->pos, fmt::format("unknown length unit `{}`: use mm, cm or m{}", n, suggestion(n, unit_names(Dim::length))));
      unit_mm = spec->factor;
      s.units = n;
    } else if (p.type == "string" && p.name == "path") {
      std::string path = string_value(au, *a, "a mesh path");
      fs::path resolved = fs::path(u.src->path()).parent_path() / path;
      if (path.empty() || diag::input_problem(resolved.string()).missing)
        fail(au, a->pos, fmt::format("cannot find mesh `{}` (looked for {}): mesh paths are relative to the recipe", path,
                                     resolved.lexically_normal().string()));
      if (const std::string why = mesh_file_problem(resolved.string()); !why.empty())
        fail(au, a->pos, fmt::format("cannot read mesh `{}`: {}", resolved.lexically_normal().string(), why));
      s.path = resolved.lexically_normal().string();
    } else {
      fail(au, a->pos, fmt::format("parameter `{}` of type {} is not used by surfaces", p.name, p.type));
    }
  }
  s.mm_per_unit = unit_mm * scale;
  s.scale = scale;
  return s;
}

Source Analyzer::auto_source(const Unit& u, const Value& v) {
  static const std::vector<std::string> families{"planes", "boundary", "points"};
  Source s;
  s.kind = SourceKind::automatic;
  s.where = loc(u, v.pos);
  if (v.kind == VK::name) {
    s.families = families;
    return s;
  }
  if (v.args.empty())
    fail(u, v.pos, "`auto()` lists no candidate family: write `auto`, or name some of `auto(planes, boundary, points)`");
  for (const auto& a : v.args) {
    if (!a.key.empty())
      fail(u, a.key_pos, fmt::format("`auto(...)` takes candidate families, not `{} = ...`: e.g. `auto(planes, points)`", a.key));
    if (a.value.kind != VK::name || std::find(families.begin(), families.end(), a.value.text) == families.end())
      fail(u, a.value.pos, fmt::format("`{}` is not a candidate family of `source = auto`{} (the families are planes, "
                                       "boundary, points)", show(a.value),
                                       a.value.kind == VK::name ? suggestion(a.value.text, families) : std::string()));
    if (std::find(s.families.begin(), s.families.end(), a.value.text) != s.families.end())
      fail(u, a.value.pos, fmt::format("candidate family `{}` is listed twice", a.value.text));
    s.families.push_back(a.value.text);
  }
  return s;
}

Source Analyzer::source(const Unit& u, const Value& v) {
  if (v.text == "auto" && (v.kind == VK::name || v.kind == VK::call)) return auto_source(u, v);
  const Builtin& b = builtin(u, v, "source", "plane(normal = [1, 0, 0], point = [0, 0, 0])` or `auto");
  auto args = bind(u, v, b);
  Source s;
  s.where = loc(u, v.pos);
  static const std::map<std::string, SourceKind> kinds{{"plane", SourceKind::plane}, {"polyline", SourceKind::polyline},
                                                       {"boundary", SourceKind::boundary}, {"point", SourceKind::point}};
  s.kind = kinds.at(v.text);
  for (const auto& p : b.decl->params) {
    const Value* a = args.at(p.name);
    const Unit& au = unit_of(a, b, u, v);
    std::string what = "`" + p.name + "`";
    if (p.type == "direction") s.normal = direction(au, *a, what.c_str());
    else if (p.type == "position") {
      Vec3 x = triple(au, *a, what.c_str(), false);
      if (s.kind == SourceKind::plane) s.point = x;
      else s.points.push_back(x);
    } else if (p.type == "positions") {
      if (a->kind != VK::list || a->items.size() < 2)
        fail(au, a->pos, fmt::format("{} is a list of at least two points `[[x, y, z], [x, y, z]]`", what));
      for (const auto& e : a->items) s.points.push_back(triple(au, e, "a point", false));
    } else {
      fail(au, a->pos, fmt::format("parameter `{}` of type {} is not used by sources", p.name, p.type));
    }
  }
  return s;
}

}  // namespace weave::lang::analysis
