// `weave compile`: recipe -> per piece W-code, chart, report and picture (the front end loads it, weave::pipeline compiles it).
#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>

#include <fmt/core.h>

#include "command.hpp"
#include "json_summary.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/geom/caches.hpp"
#include "weave/geom/pass_runner.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"
#include "weave/pipeline/scheduler_warm_up.hpp"

namespace weave::cli {

namespace {

struct CompileCliOptions {
  std::string recipe;
  lang::LoadOptions load;
  pipeline::CompileOptions compile = predicting();
  bool quiet = false;
  bool json = false;

  // The CLI predicts each surface's fabric unless told not to (--no-predict); the library
  // leaves it to its caller (pipeline::CompileOptions::predict, docs/predict.md).
  static pipeline::CompileOptions predicting() {
    pipeline::CompileOptions c;
    c.predict = true;
    return c;
  }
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

// The front end's options: with --piece, another piece's missing chart does not stop this one.
lang::LoadOptions load_options(const CompileCliOptions& o) {
  lang::LoadOptions load = o.load;
  load.piece = o.compile.piece;
  return load;
}

// The recipe as the front end loads it, the scheduler set up beside it.
lang::Recipe load_beside_warm_up(const CompileCliOptions& o) {
  const pipeline::SchedulerWarmUp warm_up;  // beside the front end, which makes no parallel call
  return lang::load_recipe(o.recipe, load_options(o));
}

// The compile's options as the CLI runs them: while the outputs are flushed to disk, the geometry's
// caches are let go and the memory the passes freed (kept by malloc for reuse, cli/main.cpp) is
// handed back on another thread, so that the exit, which unmaps every page the process still
// holds, has less to do on the wall clock (bench/notes.md, issue 23 stop 29).
pipeline::CompileOptions compile_options(const CompileCliOptions& o) {
  pipeline::CompileOptions c = o.compile;
  c.while_flushing = [] {
    geom::release_caches();
    malloc_trim(0);
  };
  return c;
}

// The --json document's `pieces`: what was compiled and the files written.
nlohmann::ordered_json pieces_json(const pipeline::CompileResult& r) {
  nlohmann::ordered_json pieces = nlohmann::ordered_json::array();
  for (const auto& p : r.pieces)
    pieces.push_back({{"piece", p.piece},
                      {"warps", p.warp_threads},
                      {"rows", p.weft_rows},
                      {"estimated_minutes", p.weaving_minutes},
                      {"files", p.files}});
  return pieces;
}

// The compile's warnings and notes on stderr (-q: no notes), once a compile whatever its outcome.
void print_warnings(const CompileCliOptions& o, const pipeline::CompileResult& r) {
  (o.quiet ? r.warnings.without_notes() : r.warnings).print(stderr);
}

// The warnings, then what was written, a line per piece (not with -q).
void print_pieces(const CompileCliOptions& o, const pipeline::CompileResult& r) {
  print_warnings(o, r);
  if (!o.quiet)
    for (const auto& p : r.pieces)
      fmt::print("{}: {} x {}, about {} min on the machine -> {}\n", p.piece, diag::count(p.warp_threads, "warp"),
                 diag::count(p.weft_rows, "row"), diag::number(p.weaving_minutes, 0), p.files.front());
}

// --json: one document on stdout (format weave-compile-1, docs/language.md), whether the
// compile succeeds or not; diagnostics still go to stderr.
int compile_json(const CompileCliOptions& o) {
  nlohmann::ordered_json j;
  j["format"] = "weave-compile-1";
  j["recipe"] = o.recipe;
  j["output_dir"] = o.compile.output_dir;
  try {
    pipeline::CompileResult r = pipeline::compile(load_beside_warm_up(o), compile_options(o));
    print_warnings(o, r);
    j["ok"] = true;
    j["pieces"] = pieces_json(r);
    j["diagnostics"] = diagnostics_json(r.warnings);
    print_json(j);
    return ok;
  } catch (const diag::UserError& e) {
    e.diagnostics().print(stderr);
    j["ok"] = false;
    j["pieces"] = nlohmann::ordered_json::array();
    j["diagnostics"] = diagnostics_json(e.diagnostics());
    print_json(j);
    return bad_input;
  } catch (const pipeline::PredictionInternalError& e) {
    // The outputs are written, the prediction broke: the pieces and the error, then exit 3.
    print_warnings(o, e.result);
    j["ok"] = false;
    j["pieces"] = pieces_json(e.result);
    j["diagnostics"] = diagnostics_json(e.result.warnings);
    j["diagnostics"].push_back({{"severity", "internal error"}, {"message", e.what()}});
    print_json(j);
    throw;
  } catch (const std::exception& e) {
    // An internal error (a bug, or out of memory) still answers with one document; main()
    // then reports it and exits 3.
    j["ok"] = false;
    j["pieces"] = nlohmann::ordered_json::array();
    j["diagnostics"] = nlohmann::ordered_json::array({{{"severity", "internal error"}, {"message", e.what()}}});
    print_json(j);
    throw;
  }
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
  if (o.json) return compile_json(o);
  try {
    print_pieces(o, pipeline::compile(load_beside_warm_up(o), compile_options(o)));
  } catch (const pipeline::PredictionInternalError& e) {
    print_pieces(o, e.result);  // written; main() reports the bug and exits 3
    throw;
  }
  return ok;
}

}  // namespace

void register_compile(Registry& r) {
  auto o = std::make_shared<CompileCliOptions>();
  CLI::App* app = r.add("compile",
                        "Compile a .weave recipe: for each piece write DIR/<piece>.wcode (the W-code), .knit (the knitting map), "
                        ".report.json, .png (the weaving map), .lengths.png (warp lengths), .wif (WIF 1.1 draft), "
                        ".jacquard.png and .html (the piece's page) and, for a surface, .predicted.ply and .strain.png (the shape "
                        "prediction; --no-predict skips it)",
                        [o] { return run_compile(*o); });
  app->add_option("RECIPE", o->recipe, "the recipe (.weave)")->required();
  app->add_option("-o,--output", o->compile.output_dir, "folder for the outputs (created when missing)")
      ->capture_default_str();
  app->add_option("--piece", o->compile.piece, "compile only this piece");
  app->add_option("--stdlib", o->load.stdlib_dir,
                  "folder of the standard library modules (default: $WEAVE_STDLIB, else ../share/weave/stdlib beside the executable, else the build tree's)");
  app->add_option("--debug-dir", o->compile.debug_dir,
                  "write the geometry passes' intermediate meshes here (created when missing)");
  app->add_option("--dump-after", o->compile.dump_after, "dump the result of this pass into --debug-dir (surface, remesh, choose_source, source, field, darts, isocurves, samples, strips, knitmap, weaving, lengths, stitches)");
  app->add_flag("--predict,!--no-predict", o->compile.predict,
                "predict each surface's fabric on its form: the report's `prediction`, <piece>.predicted.ply, "
                "<piece>.strain.png and the page's fabric (on by default; seconds a piece: 0.3-3 s on the Table 1 rows on "
                "a quiet machine, docs/predict.md); --no-predict skips it");
  app->add_flag("-q,--quiet", o->quiet, "print only errors and warnings: no notes, no summary lines");
  app->add_flag("--json", o->json,
                "print one JSON summary on stdout (format weave-compile-1, docs/language.md); diagnostics still go to stderr");
}

}  // namespace weave::cli
