// Per-piece fingerprints and the rounds of `weave watch`: load, compare, compile what changed, write all or nothing.
#include "weave/watch/incremental.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <utility>

#include <fmt/core.h>

#include "weave/diag/atomic_file.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/lang/parse.hpp"

namespace weave::watch {

namespace {

// Byte offset of a 1-based line and column in `text` (the end when past it).
std::size_t offset_of(const std::string& text, const lang::ast::Pos& pos) {
  std::size_t at = 0;
  for (int line = 1; line < pos.line && at < text.size(); ++line) {
    const std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) return text.size();
    at = nl + 1;
  }
  return std::min(text.size(), at + static_cast<std::size_t>(std::max(0, pos.column - 1)));
}

// The main file with every other piece's declaration (from its keyword to the next
// declaration) reduced to its line breaks.
std::string without_other_pieces(const diag::SourcePtr& main, const std::string& keep) {
  diag::Diagnostics ignored;
  const auto tree = lang::parse_shared(main, ignored, true);
  if (ignored.has_errors()) throw diag::UserError(ignored);
  const std::string& text = main->text();
  std::string out;
  std::size_t copied = 0;
  for (std::size_t k = 0; k < tree->decls.size(); ++k) {
    const auto& d = tree->decls[k];
    if (d.kind != lang::ast::Decl::Kind::piece || d.name == keep) continue;
    const std::size_t from = offset_of(text, d.pos);
    const std::size_t to = k + 1 < tree->decls.size() ? offset_of(text, tree->decls[k + 1].pos) : text.size();
    if (from < copied || to < from) continue;
    out.append(text, copied, from - copied);
    out.append(static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(from),
                                                   text.begin() + static_cast<std::ptrdiff_t>(to), '\n')),
               '\n');
    copied = to;
  }
  out.append(text, copied, std::string::npos);
  return out;
}

// The mesh or chart a piece reads, "" when it reads neither (a built-in surface).
std::string data_file(const lang::Piece& p) {
  if (p.surface && p.surface->kind == lang::SurfaceKind::mesh_file) return p.surface->path;
  return p.knitmap;
}

}  // namespace

std::string piece_fingerprint(const lang::Recipe& recipe, const lang::Piece& piece) {
  std::string f;
  for (std::size_t k = 0; k < recipe.sources.size(); ++k) {
    const diag::SourcePtr& s = recipe.sources[k];
    const std::string text = s->path() == recipe.path ? without_other_pieces(s, piece.name) : s->text();
    f += fmt::format("{}\n{}\n", s->path(), text.size());
    f += text;
  }
  if (const std::string path = data_file(piece); !path.empty()) {
    std::string bytes;
    const bool there = diag::read_input_if_exists(
        path, piece.knitmap.empty() ? diag::InputKind::mesh : diag::InputKind::chart, bytes);
    f += fmt::format("\n{}\n{} {:016x}", path, there ? std::to_string(bytes.size()) : "missing",
                     std::hash<std::string>{}(bytes));
  }
  return f;
}

IncrementalCompiler::IncrementalCompiler(std::string recipe_path, lang::LoadOptions load,
                                         pipeline::CompileOptions compile, CompileFn compile_fn)
    : recipe_path_(std::move(recipe_path)), load_(std::move(load)), compile_(std::move(compile)),
      compile_fn_(std::move(compile_fn)) {
  inputs_.push_back(recipe_path_);
}

Round IncrementalCompiler::run() {
  Round round;
  round.generation = generation_;
  round.inputs = inputs_;
  try {
    const lang::Recipe recipe = lang::load_recipe(recipe_path_, load_);
    std::vector<std::string> inputs = recipe.files;
    for (const auto& p : recipe.pieces)
      if (const std::string path = data_file(p);
          !path.empty() && std::find(inputs.begin(), inputs.end(), path) == inputs.end())
        inputs.push_back(path);
    round.inputs = inputs;
    inputs_ = std::move(inputs);
    round.diagnostics = recipe.warnings;

    std::map<std::string, std::string> next;
    std::map<std::string, std::string> bugs;
    for (const auto& p : recipe.pieces) {
      next[p.name] = piece_fingerprint(recipe, p);
      const auto was = fingerprints_.find(p.name);
      if (was != fingerprints_.end() && was->second == next[p.name] && warnings_.count(p.name)) {
        round.reused.push_back(p.name);
        if (const auto bug = bugs_.find(p.name); bug != bugs_.end()) bugs.insert(*bug);
        continue;
      }
      pipeline::CompileOptions one = compile_;
      one.piece = p.name;
      pipeline::CompileResult r;
      try {
        r = compile_fn_(recipe, one, /*write=*/false);
      } catch (pipeline::PredictionInternalError& e) {
        // A bug in the shape prediction: the piece's other outputs (its report's prediction
        // {error}) are written as weave compile writes them, and the session goes on.
        r = std::move(e.result);
        bugs[p.name] = e.what();
      }
      // compile() starts its warnings with the recipe's own; the rest are this piece's.
      const auto& items = r.warnings.items();
      warnings_[p.name].assign(items.begin() + static_cast<std::ptrdiff_t>(std::min(items.size(), recipe.warnings.items().size())),
                               items.end());
      round.compiled.push_back(p.name);
      for (auto& out : r.pieces) round.pieces.push_back(std::move(out));
    }
    if (recipe.pieces.empty()) compile_fn_(recipe, compile_, /*write=*/false);  // its "no pieces" error

    diag::OutputFiles files(/*create_folders=*/true);
    for (const auto& out : round.pieces)
      for (std::size_t k = 0; k < out.files.size(); ++k) files.stage(out.files[k], out.contents[k]);
    files.commit();

    for (const auto& p : recipe.pieces)
      for (const auto& d : warnings_[p.name]) round.diagnostics.add(d);
    fingerprints_ = std::move(next);
    bugs_ = std::move(bugs);
    for (const auto& [piece, bug] : bugs_) round.internal_error += (round.internal_error.empty() ? "" : "\n") + bug;
    round.ok = true;
    round.generation = ++generation_;
  } catch (const diag::UserError& e) {
    round.ok = false;
    round.diagnostics = e.diagnostics();
    // A file the errors point into (an import added since, with a mistake in it) is an input
    // too: saving the fix must start the next round.
    for (const auto& d : round.diagnostics.items())
      if (!d.where.file.empty() && std::find(round.inputs.begin(), round.inputs.end(), d.where.file) == round.inputs.end())
        round.inputs.push_back(d.where.file);
    round.compiled.clear();
    round.reused.clear();
    round.pieces.clear();
  }
  return round;
}

}  // namespace weave::watch
