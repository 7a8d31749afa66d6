// `weave check`: read and validate a W-code file (strict or extended), printing every problem found.
#include <cstdio>
#include <memory>

#include <fmt/core.h>

#include "command.hpp"
#include "json_summary.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/runtime/report.hpp"
#include "weave/runtime/load.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace weave::cli {

namespace {

struct CheckCliOptions {
  std::string file;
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

int run_check(const CheckCliOptions& o) {
  auto src = diag::SourceFile::load(o.file, diag::InputKind::wcode);
  wcode::CheckOptions opt;
  if (o.machine_warps > 0) opt.machine_warps = o.machine_warps;
  wcode::CheckResult r = wcode::check_wcode(*src, opt);
  r.diagnostics.print(stderr);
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
  CLI::App* app = r.add("check", "Validate a W-code file (strict or extended); exit 1 with located errors if bad",
                        [o] { return run_check(*o); });
  app->add_option("FILE", o->file, "the W-code file (.wcode; '-' = stdin)")->required()->type_name("FILE");
  app->add_option("--machine-warps", o->machine_warps,
                  "machine width in warps (default: the file's @machine warps=N, else the prototype's 100)")
      ->check(CLI::Range(1, 1'000'000))
      ->type_name("N");
  app->add_flag("-q,--quiet", o->quiet, "print nothing when the file is valid");
  app->add_flag("--json", o->json,
                "print one JSON summary on stdout (format weave-check-1, docs/wcode.md); diagnostics still go to stderr");
}

}  // namespace weave::cli
