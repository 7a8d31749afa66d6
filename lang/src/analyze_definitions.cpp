// Analyzer: key = value blocks, collecting declarations, materials and machines (with inheritance).
#include "analyzer.hpp"

namespace weave::lang::analysis {

std::string Analyzer::unknown_key(const std::string& key, const std::vector<std::string>& known, const char* where_kind) {
  std::string hint = suggestion(key, known);
  if (hint.empty()) {
    // A key of another kind of block (a colour in a piece): say where it belongs.
    const std::string kind = where_kind;
    const std::string material_key = key == "color" || key == "colour" || did_you_mean(key, {"color"}) == "color"
                                         ? std::string("color")
                                         : std::string();
    if (kind != "material" && !material_key.empty())
      hint = "; a colour belongs to a material (`material red : cotton { color = \"#c0392b\" }`), which the piece "
             "names with `material = red`";
  }
  if (hint.empty()) {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    hint = fmt::format("; the keys of a {} are {}", where_kind, list);
  }
  return fmt::format("unknown key `{}` in a {}{}", key, where_kind, hint);
}

int Analyzer::each_assignment(const Unit& u, const ast::Decl& d, const std::vector<std::string>& known,
                    const std::function<void(const ast::Statement&)>& apply, const char* where_kind) {
  std::map<std::string, Pos> seen;
  int unknown = 0;
  for (const auto& st : d.body) {
    try {
      if (st.kind != ast::Statement::Kind::assign) {
        if (where_kind != std::string("piece"))
          fail(u, st.pos, fmt::format("`{}` statements belong in a piece, not in a {}",
                                      st.kind == ast::Statement::Kind::inlay ? "inlay"
                                      : st.kind == ast::Statement::Kind::dart ? "dart"
                                                                              : "warp[...]",
                                      where_kind));
        apply(st);
        continue;
      }
      if (std::find(known.begin(), known.end(), st.key) == known.end() && ++unknown)
        fail(u, st.key_pos, unknown_key(st.key, known, where_kind));
      if (auto it = seen.find(st.key); it != seen.end()) {
        error(u, st.key_pos, fmt::format("`{}` is set twice in {} `{}`", st.key, where_kind, d.name));
        note(u, it->second, "first set here");
        continue;
      }
      seen[st.key] = st.key_pos;
      apply(st);
    } catch (const Reported&) {
    }
  }
  return unknown;
}

void Analyzer::collect() {
  std::map<std::string, std::pair<const ast::Decl*, const Unit*>> pieces;
  for (const auto& up : units) {
    const Unit& u = *up;
    for (const auto& d : u.file->decls) {
      auto declare = [&](auto& table, const char* what) {
        auto [it, fresh] = table.emplace(d.name, std::make_pair(&d, &u));
        if (!fresh) {
          error(u, d.name_pos, fmt::format("{} `{}` is defined twice", what, d.name));
          note(*it->second.second, it->second.first->name_pos, "first defined here");
        }
      };
      switch (d.kind) {
        case ast::Decl::Kind::import: break;
        case ast::Decl::Kind::material: declare(material_decls, "material"); break;
        case ast::Decl::Kind::machine:
          if (d.has_body) declare(machine_decls, "machine");
          break;
        case ast::Decl::Kind::piece:
          if (u.main) declare(pieces, "piece");
          else warning(u, d.name_pos, fmt::format("piece `{}` is in an imported file and is not compiled; compile {} itself",
                                                  d.name, u.src->path()));
          break;
        case ast::Decl::Kind::function: {
          auto [it, fresh] = builtins.emplace(d.name, Builtin{d.keyword, &d, &u});
          if (!fresh) {
            error(u, d.name_pos, fmt::format("built-in `{}` is declared twice", d.name));
            note(*it->second.unit, it->second.decl->name_pos, "first declared here");
          }
          break;
        }
      }
    }
  }
}

bool Analyzer::resolve_material(const std::string& name) {
  if (recipe.materials.count(name)) return true;
  auto chain = chain_of(material_decls, recipe.materials, failed_materials, name, "material", material_hint());
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) evaluate_material(*it);
  return !chain.empty();
}

void Analyzer::evaluate_material(const std::string& name) {
  // Plain references, not a structured binding: the lambdas below capture them (clang 14, the fuzz build).
  const auto& d = material_decls.at(name).first;
  const auto& u = material_decls.at(name).second;
  Material m;
  if (!d->base.empty()) {
    m = recipe.materials.at(d->base);
    used_materials.insert(d->base);
  }
  m.name = name;
  m.base = d->base;
  m.where = loc(*u, d->name_pos);
  m.from_stdlib = u->stdlib;
  const std::vector<std::string>& keys = material_keys();
  each_assignment(*u, *d, keys, [&](const ast::Statement& st) {
    const Value& v = st.value;
    if (st.key == "description") m.description = string_value(*u, v, "a description");
    else if (st.key == "diameter") m.diameter_mm = positive_length(*u, v, "a diameter");
    else if (st.key == "color") {
      std::string c = string_value(*u, v, "a colour");
      bool ok = c.size() == 7 && c[0] == '#' &&
                std::all_of(c.begin() + 1, c.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)); });
      if (!ok) fail(*u, v.pos, fmt::format("colour `{}` is not of the form \"#rrggbb\" (e.g. \"#c0392b\")", c));
      m.color = c;
    } else if (st.key == "stiff") m.stiff = boolean(*u, v);
    else if (st.key == "tolerates_uturn") m.tolerates_uturn = boolean(*u, v);
    else if (st.key == "resistance") {
      double r = quantity(*u, v, Dim::resistance);
      if (r < 0) fail(*u, v.pos, "a resistance cannot be negative");
      m.resistance_ohm_per_m = r;
    } else if (st.key == "uses") {
      if (v.kind != VK::list || v.items.empty()) fail(*u, v.pos, "`uses` is a list of roles, e.g. `[warp, weft, inlay]`");
      m.uses.clear();
      for (const auto& e : v.items) {
        std::string r = name_value(*u, e, "a role");
        if (r == "warp") m.uses.push_back(Role::warp);
        else if (r == "weft") m.uses.push_back(Role::weft);
        else if (r == "inlay") m.uses.push_back(Role::inlay);
        else fail(*u, e.pos, fmt::format("unknown role `{}`: roles are warp, weft and inlay{}", r,
                                         suggestion(r, {"warp", "weft", "inlay"})));
      }
    }
  }, "material");
  recipe.materials[name] = m;
}

bool Analyzer::resolve_machine(const std::string& name) {
  if (recipe.machines.count(name)) return true;
  auto chain = chain_of(machine_decls, recipe.machines, failed_machines, name, "machine", "");
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) evaluate_machine(*it);
  return !chain.empty();
}

void Analyzer::evaluate_machine(const std::string& name) {
  const auto& d = machine_decls.at(name).first;  // not a structured binding: captured below (clang 14)
  const auto& u = machine_decls.at(name).second;
  Machine m;
  if (!d->base.empty()) m = recipe.machines.at(d->base);
  m.name = name;
  m.base = d->base;
  m.where = loc(*u, d->name_pos);
  const std::vector<std::string>& keys = machine_keys();
  std::map<std::string, Pos> where;
  each_assignment(*u, *d, keys, [&](const ast::Statement& st) {
    const Value& v = st.value;
    where[st.key] = v.pos;
    auto time = [&] {
      double t = quantity(*u, v, Dim::time);
      if (t < 0 || t > 3.6e6) fail(*u, v.pos, fmt::format("a motion time must be between 0 and 1 hour (found {})", show(v)));
      return t;
    };
    if (st.key == "description") m.description = string_value(*u, v, "a description");
    else if (st.key == "warps") m.warps = static_cast<int>(integer(*u, v, 2, 10000, "the number of warps"));
    else if (st.key == "reed_pitch") m.reed_pitch_mm = positive_length(*u, v, "the reed pitch");
    else if (st.key == "stitch_height_min") m.stitch_height_min_mm = positive_length(*u, v, "the smallest stitch height");
    else if (st.key == "stitch_height_max") m.stitch_height_max_mm = positive_length(*u, v, "the largest stitch height");
    else if (st.key == "max_rows") m.max_rows = static_cast<int>(integer(*u, v, 1, 100000, "the row limit"));
    else if (st.key == "time_init") m.timings.init_ms = time();
    else if (st.key == "time_lift") m.timings.lift_ms = time();
    else if (st.key == "time_release_per_mm") m.timings.release_ms_per_mm = time();
    else if (st.key == "time_shuttle") m.timings.shuttle_ms = time();
    else if (st.key == "time_beat") m.timings.beat_ms = time();
    else if (st.key == "time_end") m.timings.end_ms = time();
    else if (st.key == "time_inlay") m.timings.inlay_ms = time();
  }, "machine");
  if (m.stitch_height_min_mm > m.stitch_height_max_mm) {
    Pos p = where.count("stitch_height_min") ? where["stitch_height_min"] : d->name_pos;
    error(*u, p, fmt::format("machine `{}`: the smallest stitch height ({:g} mm) exceeds the largest ({:g} mm)", name,
                             m.stitch_height_min_mm, m.stitch_height_max_mm));
  }
  recipe.machines[name] = m;
}

// A `builtin surface` declaration must match the compiler's catalogue (surfaces.hpp) parameter
// for parameter: the catalogue is the one source of truth, the declaration only spells it.
void Analyzer::check_surface_declaration(const std::string& name, const Builtin& b) {
  const SurfaceInfo* info = find_surface(name);
  if (!info) return;  // reported above
  auto show = [](auto&& params, auto&& field) {
    std::string out;
    for (const auto& p : params) out += (out.empty() ? "" : ", ") + field(p);
    return out;
  };
  auto fallback = [](bool has, const std::string& type, auto&& value) {
    if (!has) return std::string();
    if (type == "length") return fmt::format(" = {:g} mm", value());
    if (type == "angle") return fmt::format(" = {:g} deg", value());
    if (type == "number") return fmt::format(" = {:g}", value());
    return std::string(" = ...");
  };
  const Unit& u = *b.unit;
  const std::string declared = show(b.decl->params, [&](const ast::Param& p) {
    return p.name + ": " + p.type + fallback(p.has_default, p.type, [&] {
             return p.type == "number" ? plain_number(u, p.fallback)
                                       : quantity(u, p.fallback, p.type == "angle" ? Dim::angle : Dim::length);
           });
  });
  const std::string known = show(info->params, [&](const SurfaceParam& p) {
    return std::string(p.name) + ": " + std::string(p.type) + fallback(p.has_default, std::string(p.type), [&] { return p.fallback; });
  });
  if (declared != known)
    throw diag::InternalError(fmt::format("{}: `builtin surface {}({})` does not match the compiler's surface catalogue "
                                          "`{}({})` (lang/recipe/src/surfaces.cpp)",
                                          b.unit->src->path(), name, declared, name, known));
}

const std::vector<std::string>& source_names() {
  static const std::vector<std::string> names{"plane", "polyline", "boundary", "point"};
  return names;
}

void Analyzer::resolve_definitions() {
  for (const auto& [name, d] : material_decls) resolve_material(name);
  for (const auto& [name, d] : machine_decls) resolve_machine(name);
  // Built-in declarations must name something the compiler can make.
  static const std::vector<std::string> surfaces = surface_names();
  const std::vector<std::string>& sources = source_names();
  static const std::vector<std::string> types{"length", "angle", "number", "direction", "position", "positions", "string",
                                              "unit"};
  for (const auto& [name, b] : builtins) {
    const auto& known = b.kind == "surface" ? surfaces : sources;
    if (std::find(known.begin(), known.end(), name) == known.end())
      error(*b.unit, b.decl->name_pos, fmt::format("the compiler has no built-in {} `{}`{}", b.kind, name,
                                                   suggestion(name, known)));
    std::set<std::string> names;
    for (const auto& p : b.decl->params) {
      if (std::find(types.begin(), types.end(), p.type) == types.end())
        error(*b.unit, p.type_pos, fmt::format("unknown parameter type `{}`{}", p.type, suggestion(p.type, types)));
      if (!names.insert(p.name).second) error(*b.unit, p.pos, fmt::format("parameter `{}` is declared twice", p.name));
    }
    if (b.kind == "surface") check_surface_declaration(name, b);
  }
}

}  // namespace weave::lang::analysis
