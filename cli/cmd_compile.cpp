// `weave compile`: recipe -> per piece W-code, chart, report and picture (the front end loads it, weave::pipeline compiles it).
#include <cstdio>
#include <filesystem>
#include <memory>

#include <fmt/core.h>

#include "command.hpp"
#include "weave/geom/pass_runner.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"

namespace weave::cli {

namespace {

struct CompileCliOptions {
  std::string recipe;
  lang::LoadOptions load;
  pipeline::CompileOptions compile;
  bool quiet = false;
};

// --debug-dir: created when missing (with its parents), before any work.
void make_debug_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!ec && !std::filesystem::is_directory(dir, ec)) ec = std::make_error_code(std::errc::not_a_directory);
  if (ec)
    throw diag::UserError(fmt::format("--debug-dir {}: cannot create the folder: {}{}", dir, ec.message(),
                                      ec == std::errc::not_a_directory || ec == std::errc::file_exists
                                          ? " (a file is in the way; choose another folder)"
                                          : ""));
}

int run_compile(const CompileCliOptions& o) {
  // A dump request is judged before anything is read or run: the same for every pass.
  if (!o.compile.dump_after.empty()) {
    if (!geom::find_pass(o.compile.dump_after)) {
      fmt::print(stderr, "weave compile: --dump-after: there is no pass `{}`; the passes are: {}\n", o.compile.dump_after,
                 geom::pass_names());
      return bad_usage;
    }
    if (o.compile.debug_dir.empty()) {
      fmt::print(stderr, "weave compile: --dump-after {} needs --debug-dir DIR: dumps go only into the debug folder\n",
                 o.compile.dump_after);
      return bad_usage;
    }
  }
  if (!o.compile.debug_dir.empty()) make_debug_dir(o.compile.debug_dir);
  lang::LoadOptions load = o.load;
  load.piece = o.compile.piece;  // another piece's missing chart does not stop this one
  pipeline::CompileResult r = pipeline::compile(lang::load_recipe(o.recipe, load), o.compile);
  (o.quiet ? r.warnings.without_notes() : r.warnings).print(stderr);
  if (!o.quiet)
    for (const auto& p : r.pieces)
      fmt::print("{}: {} warps x {} rows, about {:.0f} min on the machine -> {}\n", p.piece, p.warp_threads, p.weft_rows,
                 p.weaving_minutes, p.files.front());
  return ok;
}

}  // namespace

void register_compile(Registry& r) {
  auto o = std::make_shared<CompileCliOptions>();
  CLI::App* app = r.add("compile",
                        "Compile a .weave recipe: for each piece write DIR/<piece>.wcode, .knit, .report.json and .png",
                        [o] { return run_compile(*o); });
  app->add_option("RECIPE", o->recipe, "the recipe (.weave)")->required();
  app->add_option("-o,--output", o->compile.output_dir, "folder for the outputs (created when missing)")
      ->capture_default_str();
  app->add_option("--piece", o->compile.piece, "compile only this piece");
  app->add_option("--stdlib", o->load.stdlib_dir,
                  "folder of the standard library modules (default: $WEAVE_STDLIB, else the installed one)");
  app->add_option("--debug-dir", o->compile.debug_dir,
                  "write the geometry passes' intermediate meshes here (created when missing)");
  app->add_option("--dump-after", o->compile.dump_after, "dump the result of this pass into --debug-dir (surface, remesh, choose_source, source, field, darts, isocurves, samples, strips, knitmap, weaving, lengths, stitches)");
  app->add_flag("-q,--quiet", o->quiet, "print only errors and warnings: no notes, no summary lines");
}

}  // namespace weave::cli
