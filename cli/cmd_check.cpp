// `weave check`: read and validate a W-code file (strict or extended), printing every problem found;
// given a recipe (.weave), run the front end on it (parse, imports, units, names) without the geometry.
#include <cstdio>
#include <memory>

#include <fmt/core.h>

#include "command.hpp"
#include "json_summary.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/hal/profile.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/runtime/report.hpp"
#include "weave/runtime/load.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace weave::cli {

namespace {

struct CheckCliOptions {
  std::string file;
  std::string stdlib;
  int machine_warps = 0;
  bool quiet = false;
  bool json = false;
};

nlohmann::ordered_json check_json(const std::string& file, bool ok, const wcode::CheckResult* r,
                                  const runtime::DryRun* dry, const diag::Diagnostics& diags) {
  nlohmann::ordered_json j;
  j["format"] = "weave-check-1";
  j["file"] = file;
  j["ok"] = ok;
  if (r && ok) {
    j["rows"] = r->summary.rows;
    j["warps"] = r->summary.warps;
    j["machine_warps"] = r->summary.machine_warps;
    j["machine_source"] = r->summary.machine_source;
  }
  if (dry) {
    j["dry_run"] = {{"machine", dry->machine},         {"rows", dry->rows},
                    {"estimated_minutes", dry->estimated_minutes}, {"seconds_per_row", dry->seconds_per_row},
                    {"warp_min_mm", dry->warp_min_mm}, {"warp_max_mm", dry->warp_max_mm},
                    {"weft_mm", dry->weft_mm}};
  }
  j["diagnostics"] = diagnostics_json(diags);
  return j;
}

bool is_recipe(const std::string& file) {
  return file.size() > 6 && file.compare(file.size() - 6, 6, ".weave") == 0;
}

// A recipe: the front end's checks only (what `weave compile` would refuse before any geometry).
int run_check_recipe(const CheckCliOptions& o) {
  if (o.machine_warps > 0) {
    fmt::print(stderr, "weave check: --machine-warps applies to W-code; a recipe names its machine (`machine NAME`)\n");
    return bad_usage;
  }
  lang::LoadOptions load;
  load.stdlib_dir = o.stdlib;
  nlohmann::ordered_json j;
  j["format"] = "weave-check-1";
  j["file"] = o.file;
  try {
    lang::Recipe recipe = lang::load_recipe(o.file, load);
    (o.quiet ? recipe.warnings.without_notes() : recipe.warnings).print(stderr);
    if (o.json) {
      j["ok"] = true;
      j["kind"] = "recipe";
      nlohmann::ordered_json pieces = nlohmann::ordered_json::array();
      for (const auto& piece : recipe.pieces) pieces.push_back(piece.name);
      j["pieces"] = pieces;
      j["machine"] = recipe.selected_machine;
      j["diagnostics"] = diagnostics_json(recipe.warnings);
      print_json(j);
    } else if (!o.quiet) {
      fmt::print("{}: ok: recipe, {} ({}), machine {}; the geometry is checked by `weave compile`\n", o.file,
                 diag::count(static_cast<long>(recipe.pieces.size()), "piece"),
                 [&] {
                   std::string names;
                   for (const auto& piece : recipe.pieces) names += (names.empty() ? "" : ", ") + piece.name;
                   return names;
                 }(),
                 recipe.selected_machine);
    }
    return ok;
  } catch (const diag::UserError& e) {
    if (!o.json) throw;
    e.diagnostics().print(stderr);
    j["ok"] = false;
    j["kind"] = "recipe";
    j["diagnostics"] = diagnostics_json(e.diagnostics());
    print_json(j);
    return bad_input;
  }
}

int run_check(const CheckCliOptions& o) {
  if (is_recipe(o.file)) return run_check_recipe(o);
  if (!o.stdlib.empty()) {
    fmt::print(stderr, "weave check: --stdlib applies to a recipe (.weave), not to W-code\n");
    return bad_usage;
  }
  auto src = diag::SourceFile::load(o.file, diag::InputKind::wcode);
  wcode::CheckOptions opt;
  if (o.machine_warps > 0) opt.machine_warps = o.machine_warps;
  // A row that repeats C in a file that does not say the machine's height range (or s_h) is
  // judged against the profile the dry run below and `weave run` without --profile use.
  const hal::Profile prototype = hal::Profile::prototype();
  opt.release_defaults = wcode::CheckOptions::ReleaseDefaults{prototype.stitch_height_max_mm, prototype.stitch_height_mm,
                                                              "the prototype's default"};
  wcode::CheckResult r = wcode::check_wcode(*src, opt);
  // -q on a valid file: its warnings only (no notes); a refused one keeps its notes (errors left out, ...).
  (o.quiet && r.ok() ? r.diagnostics.without_notes() : r.diagnostics).print(stderr);
  if (!r.ok()) {
    if (o.json) print_json(check_json(src->path(), false, &r, nullptr, r.diagnostics));
    return bad_input;
  }
  // Dry run on the simulator (runtime): every motion's interlocks, time and thread estimate.
  // The verdict is printed only once every check has passed.
  runtime::DryRun dry;
  try {
    dry = runtime::dry_run_program(r.program, src, r.summary.machine_warps);
  } catch (const diag::UserError& e) {
    if (!o.json) throw;
    e.diagnostics().print(stderr);
    diag::Diagnostics all = r.diagnostics;
    all.append(e.diagnostics());
    print_json(check_json(src->path(), false, &r, nullptr, all));
    return bad_input;
  }
  if (o.json) {
    print_json(check_json(src->path(), true, &r, &dry, r.diagnostics));
  } else if (!o.quiet) {
    fmt::print("{}: ok: {} x {} (machine limit {}, from {})\n", src->path(), diag::count(r.summary.rows, "row"),
               diag::count(r.summary.warps, "warp"), diag::count(r.summary.machine_warps, "warp"),
               r.summary.machine_source);
    fmt::print("{}: {}\n", src->path(), runtime::dry_run_summary(dry));
  }
  return ok;
}

}  // namespace

void register_check(Registry& r) {
  auto o = std::make_shared<CheckCliOptions>();
  CLI::App* app = r.add("check", "Validate a W-code file (strict or extended), or a recipe's language (.weave, no geometry); exit 1 with located errors if bad",
                        [o] { return run_check(*o); });
  app->add_option("FILE", o->file, "the W-code file (.wcode; '-' = stdin), or a recipe (.weave)")->required()->type_name("FILE");
  app->add_option("--stdlib", o->stdlib, "a recipe's standard library folder (default: the installed one)")
      ->type_name("DIR");
  app->add_option("--machine-warps", o->machine_warps,
                  "machine width in warps (default: the file's @machine warps=N, else the prototype's 100)")
      ->check(CLI::Range(1, 1'000'000))
      ->type_name("N");
  app->add_flag("-q,--quiet", o->quiet, "print nothing when the file is valid");
  app->add_flag("--json", o->json,
                "print one JSON summary on stdout (format weave-check-1, docs/wcode.md); diagnostics still go to stderr");
}

}  // namespace weave::cli
