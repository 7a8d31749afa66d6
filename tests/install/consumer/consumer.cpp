// A consumer of the installed package: compiles a recipe in-process, then reads its W-code back and checks it.
#include <cstdio>
#include <exception>
#include <string>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"

// usage: consumer RECIPE OUTDIR: writes OUTDIR/<piece>.wcode etc., as `weave compile RECIPE -o OUTDIR`.
int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer RECIPE OUTDIR\n");
    return 2;
  }
  try {
    weave::lang::LoadOptions load;
    load.stdlib_dir = WEAVE_INSTALLED_STDLIB;  // from weaveConfig.cmake: the installed stdlib
    weave::pipeline::CompileOptions options;
    options.output_dir = argv[2];
    const weave::pipeline::CompileResult r = weave::pipeline::compile(weave::lang::load_recipe(argv[1], load), options);
    for (const auto& p : r.pieces) std::printf("%s %d %d %s\n", p.piece.c_str(), p.warp_threads, p.weft_rows, p.files.front().c_str());
    return r.pieces.empty() ? 1 : 0;
  } catch (const weave::diag::UserError& e) {
    e.diagnostics().print(stderr);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 3;
  }
}
