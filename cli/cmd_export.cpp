// `weave export`: any W-code -> WIF 1.1, jacquard image and the piece's HTML page (the work is in weave::exports).
#include <algorithm>
#include <filesystem>
#include <memory>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/exports/exports.hpp"
#include "weave/exports/jacquard.hpp"
#include "weave/runtime/plan.hpp"
#include "weave/runtime/report.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/map_image.hpp"
#include "weave/wcode/wcode_reader.hpp"
#include "weave/wcode/weaving_map.hpp"

namespace fs = std::filesystem;

namespace weave::cli {

namespace {

struct ExportCliOptions {
  std::string file;
  std::string wif, jacquard, html;
  std::string knit, report;  // "" = the sibling <stem>.knit / <stem>.report.json when it exists
  int machine_warps = 0;
  bool quiet = false;
};

// A sibling file of the W-code's (same folder and stem), or "" when there is none.
std::string sibling(const std::string& wcode, const std::string& ext) {
  if (wcode == "-") return "";
  fs::path p = fs::path(wcode);
  p.replace_extension(ext);
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p.string() : "";
}

// Adds the knitting map's picture when `path`'s map is the one the W-code weaves: its weaving map
// has the W-code's size and every knitting row runs as its pick's D says (row i is pick i + 1;
// which warps a row holds depends on how it was woven, Steps 1-5 or the stitch mesh).
void add_knit(exports::PageInput& in, const std::string& path, bool given, diag::Diagnostics& warnings) {
  wcode::KnitFile knit = wcode::load_knit(path);
  wcode::require_valid(knit);
  const wcode::WeavingMap w = wcode::build_weaving_map(knit.map);
  const exports::Draft& d = in.draft;
  bool same = w.rows() == d.pick_count() && w.cols() == d.warps;
  for (int i = 1; same && i <= w.rows(); ++i) same = w.shuttle(i) == d.pick(i).shuttle;
  if (same) {
    in.knit_map_png = wcode::knit_map_png(knit.map, exports::kPagePictures);
    in.mesh = exports::woven_layout(in.draft, &knit.map);
    return;
  }
  const std::string msg = fmt::format("this knitting map ({} x {}) is not the W-code's ({} rows x {} warps){}", knit.map.rows(),
                                      knit.map.cols(), d.pick_count(), d.warps,
                                      w.rows() == d.pick_count() && w.cols() == d.warps ? ": its rows run other ways" : "");
  if (given) throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, diag::Location{path, 0, 0}, msg));
  warnings.warning(diag::Location{path, 0, 0}, msg + "; the page shows no knitting map (name one with --knit)");
}

void add_report_file(exports::PageInput& in, const std::string& path, bool given, diag::Diagnostics& warnings) {
  auto src = diag::SourceFile::load(path, diag::InputKind::report);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(src->text(), nullptr, false);
  try {
    if (j.is_discarded())
      throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, diag::Location{path, 0, 0},
                                                 "not a compile report: it is not valid JSON"));
    exports::PageInput trial = in;
    exports::add_report(trial, j, path);
    in = std::move(trial);
  } catch (const diag::UserError& e) {
    if (given) throw;
    warnings.warning(diag::Location{path, 0, 0},
                     "ignoring this report beside the W-code: " + e.diagnostics().str() + " (name one with --report)");
  }
}

int run_export(const ExportCliOptions& o) {
  auto src = diag::SourceFile::load(o.file, diag::InputKind::wcode);
  wcode::CheckOptions check;
  if (o.machine_warps > 0) check.machine_warps = o.machine_warps;
  wcode::CheckResult checked = wcode::check_wcode(*src, check);
  checked.diagnostics.print(stderr);
  if (!checked.ok()) return bad_input;

  const std::string stem = o.file == "-" ? "stdin" : fs::path(o.file).stem().string();
  // Without a named output, all three go beside the W-code; else only those named.
  exports::Paths paths{o.wif, o.jacquard, o.html};
  if (o.wif.empty() && o.jacquard.empty() && o.html.empty()) {
    if (o.file == "-")
      throw diag::UserError(diag::Diagnostic::at(diag::Severity::error, diag::Location{"<stdin>", 0, 0},
                                                 "name the outputs (--wif, --jacquard, --html) when reading stdin"));
    paths = exports::paths_beside((fs::path(o.file).parent_path() / stem).string());
  }

  exports::PageInput in;
  in.draft = exports::draft_of(checked.program, stem);
  diag::Diagnostics warnings;
  const std::string report = o.report.empty() ? sibling(o.file, ".report.json") : o.report;
  if (!report.empty()) add_report_file(in, report, !o.report.empty(), warnings);  // materials, for the WIF too
  if (!paths.html.empty()) {
    in.mesh = exports::woven_layout(in.draft);
    in.weaving_map_png = wcode::weaving_map_png(in.draft.weaving_map(), exports::kPagePictures);
    in.provenance = fmt::format("Written by weave export from {}.", src->path());
    const std::string knit = o.knit.empty() ? sibling(o.file, ".knit") : o.knit;
    if (!knit.empty()) add_knit(in, knit, !o.knit.empty(), warnings);
    // The machine's estimate, unless the report has the compiler's: a dry run on the simulator
    // (the file's @timing, else the prototype's).
    if (!in.minutes) {
      hal::Profile profile = hal::Profile::prototype();
      profile.warps = std::max(profile.warps, checked.summary.machine_warps);
      const runtime::Job job = runtime::plan(checked.program, profile, src);
      in.minutes = runtime::dry_run(job, profile).estimated_minutes;
      in.minutes_source = "a dry run on the simulator";
    }
  }
  warnings.print(stderr);

  diag::OutputFiles files(true);
  if (!paths.wif.empty()) files.stage(paths.wif, exports::write_wif(in.draft, in.materials));
  if (!paths.jacquard_png.empty()) files.stage(paths.jacquard_png, exports::jacquard_png(in.draft));
  if (!paths.html.empty()) files.stage(paths.html, exports::write_page(in));
  files.commit();
  if (!o.quiet)
    for (const std::string* p : {&paths.wif, &paths.jacquard_png, &paths.html})
      if (!p->empty()) fmt::print("{}\n", *p);
  return ok;
}

}  // namespace

void register_export(Registry& r) {
  auto o = std::make_shared<ExportCliOptions>();
  CLI::App* app = r.add("export",
                        "Export a W-code file as WIF 1.1, a 1-bit jacquard PNG and a self-contained HTML page "
                        "(default: all three beside the file; with --wif/--jacquard/--html only those)",
                        [o] { return run_export(*o); });
  app->add_option("FILE", o->file, "the W-code file (.wcode; '-' = stdin)")->required()->type_name("FILE");
  app->add_option("--wif", o->wif, "write the WIF 1.1 draft here")->type_name("FILE");
  app->add_option("--jacquard", o->jacquard, "write the 1-bit jacquard PNG here")->type_name("FILE");
  app->add_option("--html", o->html, "write the piece's page here")->type_name("FILE");
  app->add_option("--knit", o->knit, "the knitting map for the page (default: FILE's .knit beside it, if any)")
      ->type_name("KNIT");
  app->add_option("--report", o->report,
                  "the compile report for materials and warp lengths (default: FILE's .report.json beside it, if any)")
      ->type_name("JSON");
  app->add_option("--machine-warps", o->machine_warps,
                  "machine width in warps for the check (default: the file's @machine warps=N, else the prototype's 100)")
      ->check(CLI::Range(1, 1'000'000))
      ->type_name("N");
  app->add_flag("-q,--quiet", o->quiet, "print nothing but diagnostics");
}

}  // namespace weave::cli
