// Semantic analysis: imports, name resolution, units, ranges and material rules -> Recipe.
#include "analyzer.hpp"

#include "weave/diag/data_dir.hpp"

namespace weave::lang {

std::string stdlib_dir(const LoadOptions& options) {
  if (!options.stdlib_dir.empty()) return options.stdlib_dir;
  return diag::data_dir("stdlib", "WEAVE_STDLIB", WEAVE_STDLIB_DIR);
}

namespace analysis {

void Analyzer::analyse() {
  collect();
  resolve_definitions();
  // `machine NAME` in the main file selects the machine.
  recipe.selected_machine = "prototype";
  const Unit* main = nullptr;
  for (const auto& up : units)
    if (up->main) main = up.get();
  WEAVE_ASSERT(main, "the main file is loaded");
  Pos selected_at{};
  for (const auto& d : main->file->decls) {
    if (d.kind != ast::Decl::Kind::machine || d.has_body) continue;
    if (selected_at.line) {
      error(*main, d.name_pos, "a recipe selects one machine: this is the second `machine NAME` line");
      note(*main, selected_at, "the first is here");
      continue;
    }
    selected_at = d.name_pos;
    if (!recipe.machines.count(d.name)) {
      if (!machine_decls.count(d.name))
        error(*main, d.name_pos, fmt::format("unknown machine `{}`{}", d.name, suggestion(d.name, keys_of(machine_decls))));
      continue;
    }
    recipe.selected_machine = d.name;
  }
  if (!selected_at.line && !recipe.machines.count("prototype") && main->file->decls.size() > 0) {
    bool has_pieces = std::any_of(main->file->decls.begin(), main->file->decls.end(),
                                  [](const ast::Decl& d) { return d.kind == ast::Decl::Kind::piece; });
    if (has_pieces) error(*main, Pos{1, 1}, "no machine is selected and the standard `prototype` is not loaded: add `machine NAME`");
  }
  for (const auto& d : main->file->decls)
    if (d.kind == ast::Decl::Kind::piece) piece(*main, d);
  // Unused materials (the user's own, not the library's); not worth saying next to errors.
  if (!diags.has_errors())
    for (const auto& [name, m] : recipe.materials)
    if (!m.from_stdlib && !used_materials.count(name)) {
      const auto& [d, u] = material_decls.at(name);
      warning(*u, d->name_pos, fmt::format("material `{}` is never used", name));
    }
}

}  // namespace analysis

namespace {

using analysis::Analyzer;

// Diagnostics grouped (an error or warning with the notes after it) and ordered by file
// (in the order they were read), then line and column; stable otherwise.
Diagnostics in_source_order(const Diagnostics& diags, const std::vector<std::string>& files) {
  // Groups as [first, last) index ranges, sorted by their first diagnostic's place; each
  // diagnostic is copied once, into the result.
  const std::vector<Diagnostic>& items = diags.items();
  std::vector<std::pair<std::size_t, std::size_t>> groups;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].severity == Severity::note && !groups.empty()) groups.back().second = i + 1;
    else groups.emplace_back(i, i + 1);
  }
  auto rank = [&](const Diagnostic& d) {
    auto it = std::find(files.begin(), files.end(), d.where.file);
    return std::make_tuple(it == files.end() ? files.size() : static_cast<std::size_t>(it - files.begin()), d.where.line,
                           d.where.column);
  };
  std::stable_sort(groups.begin(), groups.end(),
                   [&](const auto& a, const auto& b) { return rank(items[a.first]) < rank(items[b.first]); });
  Diagnostics out;
  for (const auto& [first, last] : groups)
    for (std::size_t i = first; i < last; ++i) out.add(items[i]);
  return out;
}

Recipe run(const std::string& name, std::shared_ptr<const SourceFile> src, const LoadOptions& options) {
  Analyzer a;
  a.options = options;
  a.stdlib = stdlib_dir(options);
  a.recipe.path = name;
  a.load_all(name, std::move(src));
  if (!a.diags.has_errors()) a.analyse();
  Diagnostics sorted = in_source_order(a.diags, a.recipe.files);
  if (sorted.has_errors()) throw UserError(sorted);
  a.recipe.warnings = sorted;
  return std::move(a.recipe);
}

}  // namespace

Recipe load_recipe(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw UserError(Diagnostic::at(Severity::error, Location{path, 0, 0}, "this is a folder, not a .weave recipe"));
  return run(path, SourceFile::load(path), options);
}

Recipe analyze_text(const std::string& name, const std::string& text, const LoadOptions& options) {
  return run(name, std::make_shared<const SourceFile>(name, text), options);
}

}  // namespace weave::lang
