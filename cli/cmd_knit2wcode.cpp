// `weave knit2wcode`: knitting map (.knit) -> weaving map -> W-code, optionally with map pictures.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include <fmt/core.h>

#include "command.hpp"
#include "weave/diag/atomic_file.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/map_image.hpp"
#include "weave/wcode/wcode_writer.hpp"

namespace weave::cli {

namespace {

struct Knit2WcodeOptions {
  std::string map;
  bool strict = false;
  std::string output = "-";
  std::string png;
  int machine_warps = wcode::kPrototypeWarps;
};

int run_knit2wcode(const Knit2WcodeOptions& o) {
  wcode::KnitFile knit = wcode::load_knit(o.map);
  wcode::require_valid(knit);
  wcode::WeavingMap weaving = wcode::build_weaving_map(knit.map);

  wcode::JobInfo job;
  job.piece = o.map == "-" ? "stdin" : std::filesystem::path(o.map).stem().string();
  job.source = knit.source->path();
  job.machine_warps = o.machine_warps;
  wcode::Program program = wcode::make_program(weaving, job);
  const std::string text = o.strict ? wcode::write_strict(program) : wcode::write_wcode(program);

  if (weaving.cols() > o.machine_warps) {
    diag::Diagnostics d;
    d.warning(diag::Location{knit.source->path(), 0, 0},
              fmt::format("the weaving map needs {} warps but the machine has {}; `weave check` will refuse the "
                          "W-code unless given --machine-warps {} or more",
                          weaving.cols(), o.machine_warps, weaving.cols()));
    d.print(stderr);
  }
  // Everything is computed before anything is written; the files are then staged (folders
  // created as needed) and only renamed into place once all of them, and stdout, succeeded.
  std::vector<wcode::Picture> pictures;
  if (!o.png.empty()) pictures = wcode::map_pictures(o.png, job.piece, knit.map, weaving);
  diag::OutputFiles files(true);
  if (o.output != "-") files.stage(o.output, text);
  for (const wcode::Picture& p : pictures) files.stage(p.path, p.png);
  files.flush();  // on disk before the W-code goes to stdout
  if (o.output == "-") {
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0) {
      const int err = errno;
      throw diag::UserError(diag::Diagnostic::at(
          diag::Severity::error, diag::Location{"<stdout>", 0, 0},
          fmt::format("cannot write the W-code to standard output: {}; write it to a file with -o FILE instead",
                      std::strerror(err))));
    }
  }
  files.commit();
  return ok;
}

}  // namespace

void register_knit2wcode(Registry& r) {
  auto o = std::make_shared<Knit2WcodeOptions>();
  CLI::App* app = r.add(
      "knit2wcode", "Convert a knitting map (.knit) into W-code by Sec. 4.2 Steps 1-5 (extended form unless --strict)",
      [o] { return run_knit2wcode(*o); });
  app->add_option("MAP", o->map, "the knitting map ('-' = stdin): rows of . # > < cells, top row first, ';' comments")
      ->required()
      ->type_name("FILE");
  app->add_flag("--strict", o->strict, "write only the paper's A-E lines (no @directives or comments)");
  app->add_option("-o,--output", o->output, "write the W-code to this file (atomically; a missing folder is created) instead of stdout ('-')")
      ->type_name("FILE");
  app->add_option("--png", o->png,
                  "also draw the knitting and weaving maps: one side-by-side PNG, or two PNGs when this is a "
                  "directory (or ends in '/'; created when missing)")
      ->type_name("FILE|DIR");
  app->add_option("--machine-warps", o->machine_warps, "warps of the target machine (recorded as @machine warps=N)")
      ->check(CLI::Range(1, 1'000'000))
      ->type_name("N")
      ->capture_default_str();
}

}  // namespace weave::cli
