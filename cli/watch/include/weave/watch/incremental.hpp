// Recompiling a recipe piece by piece: only the pieces whose inputs changed since the last good round are compiled again.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"

namespace weave::watch {

/// What one round did. `ok` false: the recipe or a piece failed (`diagnostics` has the errors),
/// nothing was written and the last good outputs stay as they were.
struct Round {
  bool ok = false;
  int generation = 0;                  ///< rounds that wrote their outputs so far (this one included when ok)
  diag::Diagnostics diagnostics;       ///< the front end's and the compiled pieces' warnings, or the errors
  std::vector<std::string> compiled;   ///< pieces compiled this round, in source order
  std::vector<std::string> reused;     ///< pieces whose inputs had not changed: their outputs were kept
  std::vector<pipeline::PieceOutput> pieces;  ///< what `compiled` made (files and bytes), same order
  std::vector<std::string> inputs;     ///< every file the recipe read (recipe, imports, meshes, charts); on a
                                       ///< failed round, the last good round's list (at least the recipe) and
                                       ///< every file its errors point into
  /// The shape prediction's internal errors (bugs, pipeline::PredictionInternalError), one line a
  /// piece, of the pieces compiled this round and of those kept since such a round: their other
  /// outputs are written (the round is `ok`) and the session goes on; "" when none.
  std::string internal_error;
};

/// A piece's inputs, as one string: every file the front end loaded (the main file with the
/// other pieces' declarations blanked to their line breaks, so this piece's lines and columns
/// stay where they are), then the size and a 64-bit hash of its mesh or chart file. Two equal
/// fingerprints compile to the same outputs and the same diagnostics (the compile is
/// deterministic: same input, same bits). Throws UserError when the main file no longer
/// parses (the caller has loaded it first, so it does).
std::string piece_fingerprint(const lang::Recipe& recipe, const lang::Piece& piece);

/// Compiles `recipe_path` into `compile.output_dir`, round after round. Each round loads the
/// recipe (the front end is cheap), compiles with pipeline::compile(write = false) the pieces
/// whose fingerprint differs from the last good round's, and writes their files all or
/// nothing (diag::OutputFiles); a piece not compiled keeps its files. A round that fails
/// writes nothing and forgets nothing, so the next round compiles the same pieces again.
/// Files of a piece removed from the recipe are left in the folder.
class IncrementalCompiler {
public:
  /// How a piece is compiled: pipeline::compile unless a test gives another.
  using CompileFn = std::function<pipeline::CompileResult(const lang::Recipe&, const pipeline::CompileOptions&, bool)>;
  IncrementalCompiler(std::string recipe_path, lang::LoadOptions load, pipeline::CompileOptions compile,
                      CompileFn compile_fn = pipeline::compile);
  /// One round. Throws only internal errors other than the prediction's (those are the Round's
  /// `internal_error`); bad input is a failed Round.
  Round run();

private:
  std::string recipe_path_;
  lang::LoadOptions load_;
  pipeline::CompileOptions compile_;
  CompileFn compile_fn_;
  std::map<std::string, std::string> fingerprints_;  // piece -> inputs of its outputs on disk
  std::map<std::string, std::vector<diag::Diagnostic>> warnings_;  // piece -> its last compile's own warnings
  std::map<std::string, std::string> bugs_;  // piece -> its last compile's prediction bug (absent when none)
  std::vector<std::string> inputs_;
  int generation_ = 0;
};

}  // namespace weave::watch
