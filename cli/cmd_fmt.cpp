// `weave fmt`: lay recipes out in the one canonical style (lang::format_recipe), in place, as a check or as a diff.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "command.hpp"
#include "unified_diff.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/lang/format.hpp"

namespace weave::cli {

namespace {

struct FmtOptions {
  std::vector<std::string> files;
  bool check = false;
  bool diff = false;
};

int run_fmt(const FmtOptions& o) {
  bool refused = false, changed = false;
  for (const std::string& file : o.files) {
    std::string formatted;
    diag::SourcePtr src;
    try {
      src = diag::SourceFile::load(file, diag::InputKind::recipe);
      formatted = lang::format_recipe(src);
    } catch (const diag::UserError& e) {
      // A file that does not parse is reported and left as it is; the others are still done.
      e.diagnostics().print(stderr);
      refused = true;
      continue;
    }
    const bool differs = formatted != src->text();
    changed = changed || differs;
    if (o.check && differs) fmt::print("{}\n", src->path());
    if (o.diff) fmt::print("{}", unified_diff(src->text(), formatted, src->path(), src->path() + " (formatted)"));
    if (o.check || o.diff) continue;
    if (file == "-") fmt::print("{}", formatted);
    else if (differs) diag::write_file_atomic(file, formatted);
  }
  if (refused) return bad_input;
  return o.check && changed ? bad_input : ok;
}

}  // namespace

void register_fmt(Registry& r) {
  auto o = std::make_shared<FmtOptions>();
  CLI::App* app = r.add("fmt",
                        "Lay out .weave recipes in the canonical style (docs/language.md, \"Style\"), "
                        "keeping every comment; rewrites the files in place unless --check or --diff",
                        [o] { return run_fmt(*o); });
  app->add_option("FILE", o->files, "recipes to format ('-' = stdin, formatted to stdout)")
      ->required()
      ->type_name("FILE");
  app->add_flag("--check", o->check,
                "change nothing; list the files that would change and exit 1 if there is one");
  app->add_flag("--diff", o->diff, "change nothing; print what would change as a unified diff (exit 0 unless --check)");
  app->footer(
      "A file with a syntax error is reported (file:line:col) and left untouched; the exit code is then 1.\n"
      "Formatting keeps the meaning: the compiled outputs are the same before and after.");
}

}  // namespace weave::cli
