// Analyzer: diagnostics helpers, loading files and resolving imports (stdlib and relative, cycles).
#include "analyzer.hpp"

#include <mutex>

#include <sys/stat.h>

#include "weave/diag/source_cache.hpp"

namespace weave::lang::analysis {

namespace {

// `path` with its links and `..` resolved as far as it exists (what imports are told apart by);
// the path as written when the file system cannot say.
std::string canonical_name(const std::string& path) {
  std::error_code ec;
  std::string canonical = fs::weakly_canonical(path, ec).string();
  return ec || canonical.empty() ? path : canonical;
}

// The canonical name of a standard library file, kept once resolved (`weakly_canonical` asks
// the file system about every folder on the path) while the path still leads to the same file
// (device and inode, as diag::load_source_cached checks its copies): a module replaced or a
// symlink retargeted under a long-lived process (the REPL, the language server, watch) is
// resolved again.
std::string stdlib_canonical(const std::string& path) {
  using Id = std::pair<dev_t, ino_t>;
  struct stat st{};
  const bool found = path.find('\0') == std::string::npos && ::stat(path.c_str(), &st) == 0;
  const Id id{st.st_dev, st.st_ino};
  static std::mutex mutex;
  static std::map<std::string, std::pair<Id, std::string>> cache;
  if (found) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(path); it != cache.end() && it->second.first == id) return it->second.second;
  }
  const std::string canonical = canonical_name(path);
  if (found) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (cache.size() >= 256) cache.clear();  // a few modules per stdlib folder
    cache[path] = {id, canonical};
  }
  return canonical;
}

}  // namespace

Unit* Analyzer::load(const std::string& display, std::string canonical, std::shared_ptr<const SourceFile> src, bool is_stdlib,
           std::vector<std::string>& stack) {
  auto unit = std::make_unique<Unit>();
  unit->src = std::move(src);
  unit->stdlib = is_stdlib;
  unit->file = parse_shared(unit->src, diags, is_stdlib);
  // No canonical name given (the main file): it is asked of the file system only when the file
  // imports something, since only an import can lead back to it.
  if (canonical.empty() &&
      std::any_of(unit->file->decls.begin(), unit->file->decls.end(), [](const ast::Decl& d) { return d.kind == ast::Decl::Kind::import; }))
    canonical = canonical_name(display);
  Unit* raw = unit.get();
  units.push_back(std::move(unit));
  if (!canonical.empty()) by_path[canonical] = raw;
  recipe.files.push_back(display);
  recipe.sources.push_back(raw->src);
  stack.push_back(canonical);
  for (const auto& d : raw->file->decls)
    if (d.kind == ast::Decl::Kind::import) import(*raw, d, stack);
  stack.pop_back();
  return raw;
}

void Analyzer::import(const Unit& from, const ast::Decl& d, std::vector<std::string>& stack) {
  const std::string& what = d.name;
  std::string display;
  bool is_stdlib = false;
  if (what.empty()) {
    error(from, d.name_pos, "empty import: give a standard module (`\"materials\"`) or a file (`\"parts/common.weave\"`)");
    return;
  }
  if (is_standard_module(what)) {
    display = import_file(from.src->path(), what, stdlib);
    is_stdlib = true;
    if (const diag::InputProblem problem = diag::input_problem(display); problem) {
      std::vector<std::string> modules;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(stdlib, ec))
        if (e.path().extension() == ".weave" && e.path().stem() != "prelude") modules.push_back(e.path().stem().string());
      std::sort(modules.begin(), modules.end());
      std::string list;
      for (const auto& m : modules) list += (list.empty() ? "" : ", ") + m;
      error(from, d.name_pos,
            fmt::format("no standard module `{}` in {}{}{}", what, stdlib,
                        list.empty() ? std::string(" (is --stdlib right?)") : "; the modules are " + list,
                        suggestion(what, modules)));
      if (!problem.missing) note(from, d.name_pos, problem.why);
      return;
    }
  } else {
    display = import_file(from.src->path(), what, stdlib);
    is_stdlib = from.stdlib;
    if (const diag::InputProblem problem = diag::input_problem(display); problem.missing) {
      error(from, d.name_pos, fmt::format("cannot find `{}` (looked for {}): imports are relative to the importing file",
                                          what, display));
      return;
    } else if (!problem.why.empty()) {
      error(from, d.name_pos, fmt::format("cannot read `{}` ({}): {}", what, display, problem.why));
      return;
    }
  }
  const std::string canonical = is_stdlib ? stdlib_canonical(display) : canonical_name(display);
  if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
    std::string chain;
    auto it = std::find(stack.begin(), stack.end(), canonical);
    for (; it != stack.end(); ++it) chain += fs::path(*it).filename().string() + " -> ";
    chain += fs::path(canonical).filename().string();
    error(from, d.name_pos, fmt::format("import cycle: {}; remove one of these imports", chain));
    return;
  }
  if (by_path.count(canonical)) return;  // already loaded (diamond imports are fine)
  if (stack.size() >= kMaxImportDepth) {
    error(from, d.name_pos, fmt::format("imports are nested more than {} files deep", kMaxImportDepth));
    return;
  }
  std::shared_ptr<const SourceFile> src;
  try {
    // The standard library does not change under a long-lived process: read it once.
    src = is_stdlib ? diag::load_source_cached(display, diag::InputKind::recipe) : SourceFile::load(display, diag::InputKind::recipe);
  } catch (const UserError& e) {
    error(from, d.name_pos, fmt::format("cannot read `{}`: {}", display, e.diagnostics().items().front().message));
    return;
  }
  load(display, canonical, src, is_stdlib, stack);
}

void Analyzer::load_all(const std::string& name, std::shared_ptr<const SourceFile> main_src) {
  std::vector<std::string> stack;
  if (options.prelude) {
    std::string prelude = (fs::path(stdlib) / "prelude.weave").string();
    if (diag::input_problem(prelude))
      throw UserError(fmt::format("cannot find the standard library: {} is missing (use --stdlib DIR or set WEAVE_STDLIB)",
                                  prelude));
    load(prelude, stdlib_canonical(prelude), diag::load_source_cached(prelude), true, stack);
  }
  Unit* m = load(name, "", std::move(main_src), false, stack);
  m->main = true;
  // The main file first in `files`.
  auto it = std::find(recipe.files.begin(), recipe.files.end(), name);
  if (it != recipe.files.end()) std::rotate(recipe.files.begin(), it, it + 1);
}

}  // namespace weave::lang::analysis
