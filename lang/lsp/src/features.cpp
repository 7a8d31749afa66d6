// Hover, completion, definition, references, symbols, formatting and quick fixes over one document.
#include <algorithm>
#include <cmath>
#include <regex>

#include <fmt/core.h>

#include "document.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/lang/format.hpp"
#include "weave/lang/parse.hpp"
#include "weave/lang/surfaces.hpp"
#include "weave/lang/vocabulary.hpp"

namespace weave::lsp {

namespace {

using lang::ast::Decl;

struct Keyword {
  std::string_view word;
  std::string_view doc;
};

// The grammar's keywords (lang/include/weave/lang/grammar.hpp, kw_*), each with what it does;
// tests/lang/lsp checks that every keyword of the grammar is here.
const std::vector<Keyword>& keywords() {
  static const std::vector<Keyword> table{
      {"import", "`import \"module\"` or `import \"file.weave\"`: the materials and machines of a standard module or a file"},
      {"machine", "`machine NAME` selects the machine; `machine NAME : BASE { key = value ... }` defines one"},
      {"material", "`material NAME [: BASE] { ... }`: a thread material (diameter, color, stiffness, uses)"},
      {"piece", "`piece NAME { surface = ... }`: one woven piece, compiled to its own W-code"},
      {"builtin", "`builtin surface|source NAME(params)`: a surface or source the compiler makes (the prelude declares them)"},
      {"surface", "`surface = FUNCTION(...)`: the piece's shape, a built-in surface or `mesh(\"file.obj\")`"},
      {"source", "`source = plane(...)|polyline(...)|boundary(...)|point(...)|auto`: where the geodesic distance is zero (the centre warp)"},
      {"warp", "`warp = MATERIAL` for every warp, `warp[3, 10..20] = MATERIAL` or `warp[every K from center] = MATERIAL` for some"},
      {"inlay", "`inlay MATERIAL after rows R, ...`: the operator lays a thread in between row R and row R + 1"},
      {"after", "`inlay MATERIAL after rows R, ...`"},
      {"rows", "`inlay MATERIAL after rows R, ...`: weft rows, 1 = the first woven"},
      {"dart", "`dart from [x, y, z] to boundary` or `dart from P to Q`: a cut in the surface"},
      {"from", "`dart from P ...`, `warp[every K from center|left|right]`"},
      {"to", "`dart from P to boundary|Q`"},
      {"boundary", "`dart from P to boundary`: the dart runs to the nearest boundary point"},
      {"every", "`warp[every K from center|left|right] = MATERIAL`: every K-th warp"},
      {"by", "`stitch = WIDTH by HEIGHT`"},
  };
  return table;
}

const Keyword* find_keyword(std::string_view w) {
  for (const auto& k : keywords())
    if (k.word == w) return &k;
  return nullptr;
}

std::string_view word_of(const Document& doc, const Token& t) { return std::string_view(doc.text).substr(t.begin, t.end - t.begin); }

// The token under the cursor (a cursor just after a word still counts for it).
const Token* token_at(const std::vector<Token>& tokens, std::size_t off) {
  auto it = std::upper_bound(tokens.begin(), tokens.end(), off, [](std::size_t o, const Token& t) { return o < t.begin; });
  if (it == tokens.begin()) return nullptr;
  --it;
  if (off <= it->end && (off < it->end || it->kind != Token::Kind::punct)) return &*it;
  return nullptr;
}

std::string show_mm(double v) { return fmt::format("{}", diag::tidy(v)); }

std::string material_text(const lang::Material& m) {
  std::string uses;
  for (auto r : m.uses) uses += (uses.empty() ? "" : ", ") + std::string(lang::role_name(r));
  std::string s = fmt::format("**material {}**{}\n\n", m.name, m.base.empty() ? "" : " : " + m.base);
  if (!m.description.empty()) s += m.description + "\n\n";
  s += fmt::format("- diameter = {} mm\n- color = \"{}\"\n- stiff = {}\n- tolerates_uturn = {}\n", show_mm(m.diameter_mm), m.color,
                   m.stiff, m.tolerates_uturn);
  if (m.resistance_ohm_per_m) s += fmt::format("- resistance = {} ohm_per_m\n", show_mm(*m.resistance_ohm_per_m));
  s += fmt::format("- uses = [{}]\n\n{}:{}", uses, m.where.file, m.where.line);
  return s;
}

std::string machine_text(const lang::Machine& m) {
  const auto& t = m.timings;
  std::string s = fmt::format("**machine {}**{}\n\n", m.name, m.base.empty() ? "" : " : " + m.base);
  if (!m.description.empty()) s += m.description + "\n\n";
  s += fmt::format(
      "- warps = {}\n- reed_pitch = {} mm\n- stitch height {} mm to {} mm\n- max_rows = {}\n"
      "- time_init = {} ms, time_lift = {} ms, time_release_per_mm = {} ms, time_shuttle = {} ms, time_beat = {} ms, "
      "time_end = {} ms, time_inlay = {} ms\n\n{}:{}",
      m.warps, show_mm(m.reed_pitch_mm), show_mm(m.stitch_height_min_mm), show_mm(m.stitch_height_max_mm), m.max_rows,
      show_mm(t.init_ms), show_mm(t.lift_ms), show_mm(t.release_ms_per_mm), show_mm(t.shuttle_ms), show_mm(t.beat_ms),
      show_mm(t.end_ms), show_mm(t.inlay_ms), m.where.file, m.where.line);
  return s;
}

std::string value_text(const lang::ast::Value& v) {
  using VK = lang::ast::Value::Kind;
  switch (v.kind) {
    case VK::number: return v.text + (v.unit.empty() ? "" : " " + v.unit);
    case VK::string: return "\"" + v.text + "\"";
    case VK::list: {
      std::string s;
      for (const auto& i : v.items) s += (s.empty() ? "" : ", ") + value_text(i);
      return "[" + s + "]" + (v.unit.empty() ? "" : " " + v.unit);
    }
    default: return v.text;
  }
}

// One parameter: its type, default and accepted range (the surface catalogue's, in mm or degrees).
std::string param_text(const lang::ast::Param& p, const lang::SurfaceInfo* info) {
  std::string s = fmt::format("{}: {}", p.name, p.type);
  if (p.has_default) s += " = " + value_text(p.fallback);
  if (info)
    for (const auto& sp : info->params)
      if (sp.name == p.name && sp.max > sp.min) {
        const char* unit = sp.type == "length" ? " mm" : sp.type == "angle" ? " deg" : "";
        s += fmt::format(" ({} {} v <= {}{})", show_mm(sp.min), sp.min_open ? "<" : "<=", show_mm(sp.max), unit);
      }
  return s;
}

std::string function_text(const Decl& f) {
  const lang::SurfaceInfo* info = f.keyword == "surface" ? lang::find_surface(f.name) : nullptr;
  std::string s = fmt::format("**builtin {} {}**\n\n", f.keyword, f.name);
  for (const auto& p : f.params) s += "- " + param_text(p, info) + "\n";
  return s;
}

std::string quantity_text(std::string_view number, std::string_view unit) {
  const lang::UnitInfo* u = lang::find_unit_info(unit);
  if (!u) return fmt::format("`{} {}`: `{}` is not a unit", number, unit, unit);
  const double v = std::strtod(std::string(number).c_str(), nullptr) * u->factor;
  return fmt::format("`{} {}`: {} = {} {}", number, unit, u->quantity, diag::tidy(v), u->base);
}

json markdown(const std::string& text, const Lines& lines, const Token& t) {
  return {{"contents", {{"kind", "markdown"}, {"value", text}}},
          {"range", to_json(Range{lines.position_of(t.begin), lines.position_of(t.end)})}};
}

json location(const diag::Location& where) {
  const Position p{std::max(where.line - 1, 0), std::max(where.column - 1, 0)};
  return {{"uri", path_to_uri(where.file)}, {"range", to_json(Range{p, p})}};
}

// The syntax tree of the current text (errors ignored: what parsed is there).
lang::ast::File tree_of(const Document& doc) {
  diag::Diagnostics ignored;
  return lang::parse(std::make_shared<const diag::SourceFile>(doc.path, doc.text), ignored);
}

// Where `name` is declared: in this document's own text first (always current), then in the
// last good recipe (the imports and the standard library), then the prelude's functions.
std::optional<json> declaration_of(const Document& doc, const Library& lib, const std::string& name) {
  for (const auto& d : tree_of(doc).decls)
    if ((d.kind == Decl::Kind::material || d.kind == Decl::Kind::piece || (d.kind == Decl::Kind::machine && d.has_body)) &&
        d.name == name)
      return location({doc.path, d.name_pos.line, d.name_pos.column});
  if (doc.recipe) {
    if (auto it = doc.recipe->materials.find(name); it != doc.recipe->materials.end()) return location(it->second.where);
    if (auto it = doc.recipe->machines.find(name); it != doc.recipe->machines.end()) return location(it->second.where);
  }
  if (const Decl* f = lib.function(name)) return location({lib.prelude->source ? lib.prelude->source->path() : "", f->name_pos.line, f->name_pos.column});
  return std::nullopt;
}

json item(std::string label, int kind, std::string detail, std::string insert = "") {
  json j = {{"label", label}, {"kind", kind}, {"detail", std::move(detail)}};
  if (!insert.empty()) j["insertText"] = std::move(insert);
  return j;
}

// The text around a position: its lines, its tokens and the token under it (nullptr when none).
struct Cursor {
  Cursor(const Document& doc, Position at) : lines(doc.text), tokens(lex(doc.text)), token(token_at(tokens, lines.offset_of(at))) {}
  Cursor(const Cursor&) = delete;
  Cursor& operator=(const Cursor&) = delete;
  std::size_t index() const { return static_cast<std::size_t>(token - tokens.data()); }
  const Lines lines;
  const std::vector<Token> tokens;
  const Token* const token;
};

// LSP CompletionItemKind values.
enum : int { k_function = 3, k_field = 5, k_variable = 6, k_class = 7, k_module = 9, k_unit = 11, k_value = 12, k_keyword = 14, k_constant = 21 };

}  // namespace

json hover(const Document& doc, const Library& lib, Position at) {
  const Cursor cur(doc, at);
  const Lines& lines = cur.lines;
  const std::vector<Token>& tokens = cur.tokens;
  const Token* t = cur.token;
  if (!t) return nullptr;
  const std::size_t i = cur.index();
  const auto same_line = [&](const Token& a, const Token& b) {
    return doc.text.find('\n', a.end) >= b.begin;
  };
  // A quantity: the number or its unit.
  if (t->kind == Token::Kind::number && i + 1 < tokens.size() && tokens[i + 1].kind == Token::Kind::ident &&
      same_line(*t, tokens[i + 1]) && !find_keyword(word_of(doc, tokens[i + 1])))
    return markdown(quantity_text(word_of(doc, *t), word_of(doc, tokens[i + 1])), lines, *t);
  if (t->kind == Token::Kind::ident && i > 0 && tokens[i - 1].kind == Token::Kind::number && same_line(tokens[i - 1], *t))
    return markdown(quantity_text(word_of(doc, tokens[i - 1]), word_of(doc, *t)), lines, *t);
  if (t->kind == Token::Kind::number) return markdown(fmt::format("`{}`: a number without a unit", word_of(doc, *t)), lines, *t);
  if (t->kind != Token::Kind::ident) return nullptr;
  const std::string w(word_of(doc, *t));
  if (doc.recipe) {
    if (auto it = doc.recipe->materials.find(w); it != doc.recipe->materials.end()) return markdown(material_text(it->second), lines, *t);
    if (auto it = doc.recipe->machines.find(w); it != doc.recipe->machines.end()) return markdown(machine_text(it->second), lines, *t);
  }
  // `boundary` is a keyword (`to boundary`) and a source (`boundary(...)`): a call is the function.
  const bool called = i + 1 < tokens.size() && word_of(doc, tokens[i + 1]) == "(";
  const Keyword* k = find_keyword(w);
  if (k && !called) return markdown(fmt::format("**{}** (keyword)\n\n{}", k->word, k->doc), lines, *t);
  if (const Decl* f = lib.function(w)) return markdown(function_text(*f), lines, *t);
  return nullptr;
}

json completion(const Document& doc, const Library& lib, Position at) {
  const Lines lines(doc.text);
  const std::size_t off = lines.offset_of(at);
  const std::size_t line_begin = lines.offset_of(Position{at.line, 0});
  const std::string_view line = std::string_view(doc.text).substr(line_begin, off - line_begin);
  json items = json::array();
  // Inside a comment or a string: only an import's module.
  bool in_string = false;
  for (const char c : line) {
    if (c == '"') in_string = !in_string;
    else if (c == '#' && !in_string) return items;
  }
  if (in_string) {
    if (std::regex_search(std::string(line), std::regex("^\\s*import\\s+\"[^\"]*$")))
      for (const auto& m : lib.modules) items.push_back(item(m, k_module, "standard module"));
    return items;
  }
  // The block and the call the cursor is in, from the tokens before it.
  std::string block, call;
  int depth = 0;
  std::vector<std::string> calls;
  std::string last_decl;
  const std::vector<Token> tokens = lex(std::string_view(doc.text).substr(0, off));
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const std::string_view w = word_of(doc, tokens[k]);
    if (tokens[k].kind == Token::Kind::ident && depth == 0 && (w == "piece" || w == "material" || w == "machine")) last_decl = w;
    if (w == "{") {
      ++depth;
      block = last_decl;
    } else if (w == "}") {
      depth = std::max(depth - 1, 0);
      calls.clear();
    } else if (w == "(") {
      calls.push_back(k > 0 && tokens[k - 1].kind == Token::Kind::ident ? std::string(word_of(doc, tokens[k - 1])) : "");
    } else if (w == ")" && !calls.empty()) {
      calls.pop_back();
    }
  }
  if (depth == 0) block.clear();
  // The word being typed, and what comes before it on the line.
  std::size_t word_begin = line.size();
  while (word_begin > 0 && (std::isalnum(static_cast<unsigned char>(line[word_begin - 1])) || line[word_begin - 1] == '_')) --word_begin;
  std::string before(line.substr(0, word_begin));
  while (!before.empty() && (before.back() == ' ' || before.back() == '\t')) before.pop_back();
  // A number, a space, then the cursor (or a word begun): a unit comes next.
  const bool typed_number = word_begin > before.size() &&
                            std::regex_search(before, std::regex("(^|[^\\w.])-?\\d+(\\.\\d+)?([eE][+-]?\\d+)?$"));
  if (typed_number) {
    for (const auto& u : lang::units())
      items.push_back(item(std::string(u.name), k_unit, fmt::format("{}: 1 {} = {} {}", u.quantity, u.name, diag::tidy(u.factor), u.base)));
    return items;
  }
  if (!calls.empty() && (before.ends_with("(") || before.ends_with(","))) {
    if (const Decl* f = lib.function(calls.back())) {
      const lang::SurfaceInfo* info = f->keyword == "surface" ? lang::find_surface(f->name) : nullptr;
      for (const auto& p : f->params) items.push_back(item(p.name, k_field, param_text(p, info), p.name + " = "));
      return items;
    }
  }
  if (before.empty()) {
    if (depth == 0) {
      for (const char* k : {"import", "machine", "material", "piece"}) items.push_back(item(k, k_keyword, std::string(find_keyword(k)->doc)));
      return items;
    }
    const std::vector<std::string>& keys = block == "piece" ? lang::piece_keys() : block == "material" ? lang::material_keys() : lang::machine_keys();
    for (const auto& k : keys) items.push_back(item(k, k_field, fmt::format("{} key", block), k + " = "));
    if (block == "piece")
      for (const char* k : {"warp", "inlay", "dart"}) items.push_back(item(std::string(k) + " ", k_keyword, std::string(find_keyword(k)->doc)));
    return items;
  }
  // A value: the names in scope.
  if (before.ends_with("=") || before.ends_with(":") || before.ends_with("(") || before.ends_with(",") || before.ends_with(" by") ||
      before.ends_with("inlay") || before.ends_with("machine")) {
    if (doc.recipe) {
      for (const auto& [name, m] : doc.recipe->materials) items.push_back(item(name, k_constant, "material: " + m.description));
      for (const auto& [name, m] : doc.recipe->machines) items.push_back(item(name, k_class, "machine: " + m.description));
    }
    for (const auto& d : lib.prelude->decls)
      if (d.kind == Decl::Kind::function) items.push_back(item(d.name, k_function, "builtin " + d.keyword, d.name + "("));
    for (const auto& d : tree_of(doc).decls)
      if (d.kind == Decl::Kind::piece) items.push_back(item(d.name, k_variable, "piece"));
      else if (d.kind == Decl::Kind::import) items.push_back(item(d.name, k_module, "import"));
    items.push_back(item("auto", k_value, "chosen by the compiler"));
    return items;
  }
  return items;
}

json definition(const Document& doc, const Library& lib, Position at) {
  const Cursor cur(doc, at);
  const Token* t = cur.token;
  if (!t) return nullptr;
  if (t->kind == Token::Kind::string && cur.index() > 0 && word_of(doc, cur.tokens[cur.index() - 1]) == "import") {
    std::string what(word_of(doc, *t).substr(1));
    if (!what.empty() && what.back() == '"') what.pop_back();
    return location({lang::import_file(doc.path, what, lib.stdlib), 1, 1});
  }
  if (t->kind != Token::Kind::ident) return nullptr;
  if (auto loc = declaration_of(doc, lib, std::string(word_of(doc, *t)))) return *loc;
  return nullptr;
}

json references(const Document& doc, const Library& lib, Position at, bool include_declaration) {
  const Cursor cur(doc, at);
  const Lines& lines = cur.lines;
  const Token* t = cur.token;
  json out = json::array();
  if (!t || t->kind != Token::Kind::ident) return out;
  const std::string name(word_of(doc, *t));
  const auto decl = declaration_of(doc, lib, name);
  if (!decl) return out;
  const std::string uri = path_to_uri(doc.path);
  const bool decl_here = (*decl)["uri"] == uri;
  const Position decl_at = position_from((*decl)["range"]["start"]);
  if (include_declaration && !decl_here) out.push_back(*decl);
  for (const Token& k : cur.tokens) {
    if (k.kind != Token::Kind::ident || word_of(doc, k) != name) continue;
    const Range r{lines.position_of(k.begin), lines.position_of(k.end)};
    if (!include_declaration && decl_here && r.start == decl_at) continue;
    out.push_back({{"uri", uri}, {"range", to_json(r)}});
  }
  return out;
}

json document_symbols(const Document& doc) {
  const Lines lines(doc.text);
  const std::vector<Token> tokens = lex(doc.text);
  json out = json::array();
  for (const auto& d : tree_of(doc).decls) {
    int kind = 0;
    std::string detail;
    if (d.kind == Decl::Kind::piece) kind = 23, detail = "piece";              // Struct
    else if (d.kind == Decl::Kind::material) kind = 14, detail = "material";   // Constant
    else if (d.kind == Decl::Kind::machine) kind = 5, detail = d.has_body ? "machine" : "selected machine";  // Class
    else continue;
    const Position start = lines.position_of_column(d.pos.line, d.pos.column);
    const Position name_start = lines.position_of_column(d.name_pos.line, d.name_pos.column);
    const Position name_end{name_start.line, name_start.character + static_cast<int>(d.name.size())};
    Position end = name_end;
    if (d.has_body || d.kind != Decl::Kind::machine) {
      // The block's closing brace, matched from its opening one.
      const std::size_t open = lines.offset_of(lines.position_of_column(d.body_pos.line, d.body_pos.column));
      int depth = 0;
      for (const Token& k : tokens) {
        if (k.begin < open || k.kind != Token::Kind::punct) continue;
        if (doc.text[k.begin] == '{') ++depth;
        else if (doc.text[k.begin] == '}' && --depth == 0) {
          end = lines.position_of(k.end);
          break;
        }
      }
    }
    out.push_back({{"name", d.name}, {"detail", detail}, {"kind", kind}, {"range", to_json(Range{start, end})},
                   {"selectionRange", to_json(Range{name_start, name_end})}});
  }
  return out;
}

json formatting(const Document& doc) {
  std::string formatted;
  try {
    formatted = lang::format_recipe(std::make_shared<const diag::SourceFile>(doc.path, doc.text));
  } catch (const diag::UserError&) {
    return json::array();  // a syntax error: nothing to do (the diagnostics say where)
  }
  if (formatted == doc.text) return json::array();
  return json::array({{{"range", to_json(Range{{0, 0}, Lines(doc.text).end()})}, {"newText", formatted}}});
}

json code_actions(const Document& doc, Range range) {
  json out = json::array();
  for (const json& d : doc.published) {
    if (!d.contains("data")) continue;
    const Range r = range_from(d["range"]);
    // Clients ask with the cursor's position or the selection: a fix is offered for the lines it touches.
    if (r.end.line < range.start.line || range.end.line < r.start.line) continue;
    const std::string replacement = d["data"]["replacement"];
    const Lines lines(doc.text);
    const std::string old = doc.text.substr(lines.offset_of(r.start), lines.offset_of(r.end) - lines.offset_of(r.start));
    // A misspelt string (an import's module) keeps its quotes.
    const std::string text = old.size() >= 2 && old.front() == '"' && old.back() == '"' ? "\"" + replacement + "\"" : replacement;
    out.push_back({{"title", fmt::format("Replace `{}` with `{}`", old, text)},
                   {"kind", "quickfix"},
                   {"isPreferred", true},
                   {"diagnostics", json::array({d})},
                   {"edit", {{"changes", {{doc.uri, json::array({{{"range", d["range"]}, {"newText", text}}})}}}}}});
  }
  return out;
}

/// The keyword words the server documents (tests compare them with the grammar's).
std::vector<std::string> documented_keywords() {
  std::vector<std::string> out;
  for (const auto& k : keywords()) out.emplace_back(k.word);
  return out;
}

}  // namespace weave::lsp
