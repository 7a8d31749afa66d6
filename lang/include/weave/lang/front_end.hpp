// The recipe front end: read a .weave file and its imports, parse, and analyse into a typed Recipe.
#pragma once

#include <string>

#include "weave/lang/recipe.hpp"

namespace weave::lang {

struct LoadOptions {
  /// Folder of the standard library modules; "" = $WEAVE_STDLIB, else the installed
  /// <bin>/../share/weave/stdlib beside the executable, else the build tree's (diag::data_dir).
  std::string stdlib_dir;
  /// Load stdlib/prelude.weave (machines and built-in surfaces) before the recipe.
  bool prelude = true;
  /// The one piece the caller will compile ("" = every piece): the other pieces are still
  /// analysed, but their chart files are not looked for (`compile --piece`).
  std::string piece;
};

/// The stdlib folder `options` resolves to.
std::string stdlib_dir(const LoadOptions& options = {});

/// Loads `path` and everything it imports, parses and analyses it. Returns the recipe
/// with its warnings; throws UserError carrying every error found (and the warnings).
Recipe load_recipe(const std::string& path, const LoadOptions& options = {});

/// The same for text held in memory; `name` is what diagnostics print, and relative
/// imports and files resolve against its folder.
Recipe analyze_text(const std::string& name, const std::string& text, const LoadOptions& options = {});

}  // namespace weave::lang
