// Analyzer: pieces (shape, stitch, machine, materials, warps, in-lays, darts) and their checks.
#include "analyzer.hpp"

#include <map>

#include "weave/diag/numbers.hpp"

namespace weave::lang::analysis {

const Material& Analyzer::material_ref(const Unit& u, const std::string& name, Pos pos, Role role) {
  auto it = recipe.materials.find(name);
  if (it == recipe.materials.end()) {
    if (material_decls.count(name)) throw Reported{};  // its own definition failed and was reported
    fail(u, pos, fmt::format("unknown material `{}`{}{}", name, suggestion(name, keys_of(material_decls)), material_hint()));
  }
  used_materials.insert(name);
  const Material& m = it->second;
  if (role == Role::weft && m.stiff && !m.tolerates_uturn)
    fail(u, pos, fmt::format("`{}` is stiff and cannot make the weft's U-turn at each row end: use it as a warp, or lay "
                             "it in between rows with `inlay {} after rows ...`",
                             name, name));
  if (!m.allows(role)) {
    std::string uses;
    for (Role r : m.uses) uses += (uses.empty() ? "" : ", ") + std::string(role_name(r));
    fail(u, pos, fmt::format("`{}` cannot be used as {} (it is made for: {})", name,
                             role == Role::inlay ? "an in-lay" : std::string("a ") + role_name(role), uses));
  }
  return m;
}

double Analyzer::estimated_rows(const Surface& s, double height_mm) {
  const auto& info = surface_info(s.kind);
  return info.extent ? info.extent(s.params) / height_mm : 0.0;  // a mesh is measured once read (pipeline)
}

void Analyzer::piece(const Unit& u, const ast::Decl& d) {
  Piece p;
  p.name = d.name;
  p.where = loc(u, d.name_pos);
  p.machine = recipe.selected_machine;
  std::map<std::string, const ast::Statement*> set;
  const std::vector<std::string>& keys = piece_keys();
  // A misspelt key would also read as a missing one: then say only the first.
  const bool misspelt = each_assignment(u, d, keys, [&](const ast::Statement& st) {
    if (st.kind == ast::Statement::Kind::assign) set[st.key] = &st;
  }, "piece") > 0;

  auto guarded = [&](const char* key, const std::function<void(const ast::Statement&)>& f) {
    auto it = set.find(key);
    if (it == set.end()) return false;
    try {
      f(*it->second);
    } catch (const Reported&) {
    }
    return true;
  };

  guarded("machine", [&](const ast::Statement& st) {
    std::string m = name_value(u, st.value, "a machine");
    if (!recipe.machines.count(m)) {
      if (machine_decls.count(m)) throw Reported{};
      fail(u, st.value.pos, fmt::format("unknown machine `{}`{}", m, suggestion(m, keys_of(machine_decls))));
    }
    p.machine = m;
  });
  const Machine* machine = recipe.machines.count(p.machine) ? &recipe.machines.at(p.machine) : nullptr;

  bool has_surface = guarded("surface", [&](const ast::Statement& st) { p.surface = surface(u, st.value); });
  bool has_chart = guarded("knitmap", [&](const ast::Statement& st) {
    std::string path = string_value(u, st.value, "a knitting chart path");
    fs::path resolved = fs::path(u.src->path()).parent_path() / path;
    p.knitmap_where = loc(u, st.value.pos);
    const bool wanted = options.piece.empty() || options.piece == d.name;
    const diag::InputProblem problem = wanted ? diag::input_problem(resolved.string()) : diag::InputProblem{};
    if (path.empty() || problem.missing)
      fail(u, st.value.pos, fmt::format("cannot find chart `{}` (looked for {}): chart paths are relative to the recipe",
                                        path, resolved.lexically_normal().string()));
    if (!problem.why.empty())
      fail(u, st.value.pos, fmt::format("cannot read chart `{}` ({}): {}", path, resolved.lexically_normal().string(),
                                        problem.why));
    p.knitmap = resolved.lexically_normal().string();
  });
  if (has_surface && has_chart) {
    error(u, set["knitmap"]->key_pos, fmt::format("piece `{}` has both `surface` and `knitmap`: keep one", d.name));
    note(u, set["surface"]->key_pos, "`surface` is set here");
  } else if (!has_surface && !has_chart && !misspelt) {
    error(u, d.name_pos, fmt::format("piece `{}` needs a shape: `surface = hemisphere(radius = 46 mm)` or `knitmap = \"FILE.knit\"`",
                                     d.name));
  }
  if (has_chart && !has_surface)
    for (const char* k : {"source", "darts"})
      if (set.count(k)) error(u, set[k]->key_pos, fmt::format("`{}` shapes a surface; a `knitmap` piece has no geometry (remove it)", k));

  guarded("source", [&](const ast::Statement& st) { p.source = source(u, st.value); });
  if (!set.count("source")) p.source.where = p.where;
  guarded("darts", [&](const ast::Statement& st) {
    std::string v = name_value(u, st.value, "`auto` or `none`");
    if (v != "auto" && v != "none")
      fail(u, st.value.pos, fmt::format("`darts` is `auto` or `none` (or write `dart from [x, y, z] to boundary` lines){}",
                                        suggestion(v, {"auto", "none"})));
    p.auto_darts = v == "auto";
  });

  bool has_stitch = guarded("stitch", [&](const ast::Statement& st) {
    const Value& v = st.value;
    p.stitch_where = loc(u, v.pos);
    if (v.kind == VK::pair) p.stitch_height_where = loc(u, v.items[1].pos);
    if (v.kind != VK::pair)
      fail(u, v.pos, fmt::format("`stitch` is `WIDTH by HEIGHT`, e.g. `2 mm by 1 mm`; found `{}`", show(v)));
    double w = length(u, v.items[0]);
    double h = length(u, v.items[1]);
    p.stitch_width_mm = w;
    p.stitch_height_mm = h;
    if (machine && std::fabs(w - machine->reed_pitch_mm) > 1e-6)
      error(u, v.items[0].pos, fmt::format("stitch width {} must equal the reed pitch of machine `{}` ({}): the reed "
                                           "fixes it; write `{} by ...`",
                                           diag::mm(w), machine->name, diag::mm(machine->reed_pitch_mm),
                                           diag::mm(machine->reed_pitch_mm)));
    if (!(h > 0)) fail(u, v.items[1].pos, fmt::format("stitch height must be greater than 0 (found {})", show(v.items[1])));
    if (machine) {
      if (h < machine->stitch_height_min_mm)
        fail(u, v.items[1].pos, fmt::format("stitch height {} is below machine `{}`'s smallest, {}", diag::mm(h),
                                            machine->name, diag::mm(machine->stitch_height_min_mm)));
      if (h > machine->stitch_height_max_mm)
        fail(u, v.items[1].pos, fmt::format("stitch height {} is above machine `{}`'s largest, {}", diag::mm(h),
                                            machine->name, diag::mm(machine->stitch_height_max_mm)));
    }
  });

  bool has_warp = guarded("warp", [&](const ast::Statement& st) {
    p.warp = name_value(u, st.value, "a material");
    material_ref(u, p.warp, st.value.pos, Role::warp);
  });
  bool has_weft = guarded("weft", [&](const ast::Statement& st) {
    p.weft = name_value(u, st.value, "a material");
    p.weft_where = loc(u, st.value.pos);
    material_ref(u, p.weft, st.value.pos, Role::weft);
  });
  if (!has_stitch && !misspelt) error(u, d.name_pos, fmt::format("piece `{}` needs `stitch = WIDTH by HEIGHT` (e.g. `2 mm by 1 mm`)", d.name));
  if (!has_warp && !misspelt) error(u, d.name_pos, fmt::format("piece `{}` needs a warp material (e.g. `warp = cotton`)", d.name));
  if (!has_weft && !misspelt) error(u, d.name_pos, fmt::format("piece `{}` needs a weft material (e.g. `weft = cotton`)", d.name));

  // The sane-size guard: refuse a map too large to make, before any geometry runs. A mesh surface
  // has no extent until it is read: the pipeline checks it right after reading (fit_surface_extent).
  if (machine && p.surface && p.stitch_height_mm >= machine->stitch_height_min_mm &&
      p.stitch_height_mm <= machine->stitch_height_max_mm) {
    double rows = estimated_rows(*p.surface, p.stitch_height_mm);
    if (rows > machine->max_rows)
      error(u, set["stitch"]->value.items[1].pos,
            fmt::format("stitch height {} would need about {} for this surface; machine `{}` weaves at most {} "
                        "(use a larger stitch height)",
                        diag::mm(p.stitch_height_mm), diag::count(std::llround(rows), "row"), machine->name,
                        machine->max_rows));
  }

  // Repeatable statements.
  std::map<std::pair<std::string, int>, Pos> inlay_rows;  // (material, row) -> where first given
  for (const auto& st : d.body) {
    try {
      if (st.kind == ast::Statement::Kind::warp_select) {
        WarpSelector s;
        s.where = loc(u, st.pos);
        s.material = name_value(u, st.value, "a material");
        const auto& sel = st.selector;
        if (sel.every > 0 || !sel.from.empty()) {
          s.kind = WarpSelector::Kind::every;
          if (!sel.every_too_large.empty()) fail(u, sel.every_pos, too_large(sel.every_too_large));
          if (sel.every < 1) fail(u, sel.every_pos, "`every` needs a count of at least 1");
          if (machine && sel.every > machine->warps)
            fail(u, sel.every_pos, fmt::format("`every {}` skips more warps than machine `{}` has ({})", sel.every,
                                               machine->name, machine->warps));
          s.every = static_cast<int>(sel.every);
          if (sel.from != "center" && sel.from != "left" && sel.from != "right")
            fail(u, sel.from_pos, fmt::format("`from` is `center`, `left` or `right`, not `{}`{}", sel.from,
                                              suggestion(sel.from, {"center", "left", "right"})));
          s.from = sel.from;
        } else {
          for (const auto& it : sel.items) {
            if (!it.too_large.empty()) fail(u, it.too_large_pos, too_large(it.too_large));
            if (it.first < 1) fail(u, it.pos, "warps are numbered from 1");
            if (it.last < it.first)
              fail(u, it.pos, fmt::format("the range {}..{} is empty: write the smaller number first", it.first, it.last));
            if (machine && it.last > machine->warps)
              fail(u, it.pos, fmt::format("warp {} does not exist: machine `{}` has {} warps", it.last, machine->name,
                                          machine->warps));
            s.ranges.emplace_back(static_cast<int>(it.first), static_cast<int>(it.last));
            s.range_where.push_back(loc(u, it.last_pos.line ? it.last_pos : it.pos));
          }
        }
        material_ref(u, s.material, st.value.pos, Role::warp);
        p.warp_selectors.push_back(s);
      } else if (st.kind == ast::Statement::Kind::inlay) {
        Inlay in;
        in.material = st.key;
        in.where = loc(u, st.pos);
        material_ref(u, st.key, st.key_pos, Role::inlay);
        for (const auto& it : st.rows) {
          if (!it.too_large.empty()) fail(u, it.too_large_pos, too_large(it.too_large));
          if (it.first < 1) fail(u, it.pos, "rows are numbered from 1");
          if (it.last < it.first)
            fail(u, it.pos, fmt::format("the range {}..{} is empty: write the smaller number first", it.first, it.last));
          if (machine && it.last > machine->max_rows)
            fail(u, it.pos, fmt::format("row {} is beyond machine `{}`'s {} rows", it.last, machine->name, machine->max_rows));
          for (long long r = it.first; r <= it.last; ++r) {
            const Pos at = r > it.first && it.last_pos.line ? it.last_pos : it.pos;
            // The same thread twice after one row would be two @inlay pauses for one in-lay.
            const auto [first, fresh] = inlay_rows.emplace(std::make_pair(st.key, static_cast<int>(r)), at);
            if (!fresh) {
              error(u, at, fmt::format("in-lay `{}` after row {} is already given at line {}, column {}: list each row "
                                       "once",
                                       st.key, r, first->second.line, first->second.column));
              continue;
            }
            in.after_rows.push_back(static_cast<int>(r));
            in.row_where.push_back(loc(u, at));
          }
        }
        p.inlays.push_back(in);
      } else if (st.kind == ast::Statement::Kind::dart) {
        if (has_chart && !has_surface) fail(u, st.pos, "a `knitmap` piece has no geometry: remove the `dart`");
        if (p.auto_darts) fail(u, st.pos, "`darts = auto` places darts itself: remove it or the explicit `dart` lines");
        Dart dart;
        dart.where = loc(u, st.pos);
        dart.from = triple(u, st.value, "a dart's start point", false);
        dart.to_boundary = st.to_boundary;
        if (!st.to_boundary) dart.to = triple(u, st.to, "a dart's end point", false);
        p.darts.push_back(dart);
      }
    } catch (const Reported&) {
    }
  }
  recipe.pieces.push_back(std::move(p));
}

}  // namespace weave::lang::analysis
