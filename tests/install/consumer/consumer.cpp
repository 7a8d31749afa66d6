// A consumer of the installed package: compiles a recipe in-process, nothing written, and prints the W-code it holds.
#include <cstdio>
#include <exception>
#include <string>

#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"
#include "weave/pipeline/compile.hpp"

// usage: consumer RECIPE PIECE: prints PIECE's W-code, the bytes `weave compile RECIPE` writes to PIECE.wcode.
int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer RECIPE PIECE\n");
    return 2;
  }
  try {
    weave::lang::LoadOptions load;
    load.stdlib_dir = WEAVE_INSTALLED_STDLIB;  // from weaveConfig.cmake: the installed stdlib
    weave::pipeline::CompileOptions options;
    options.piece = argv[2];
    const weave::pipeline::CompileResult r =
        weave::pipeline::compile(weave::lang::load_recipe(argv[1], load), options, /*write=*/false);
    const std::string& wcode = r.pieces.at(0).contents.at(0);  // files[0] is the .wcode
    std::fwrite(wcode.data(), 1, wcode.size(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  } catch (const weave::diag::UserError& e) {
    e.diagnostics().print(stderr);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 3;
  }
}
