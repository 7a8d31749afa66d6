// Fuzz target `recipe`: .weave text through the front end (parse and analyse, imports included; no geometry).
#include <cstdint>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Named inside tests/data/lang/good, so that the seeds' relative imports resolve.
  static const std::string name = std::string(WEAVE_FUZZ_RECIPE_DIR) + "/fuzz-input.weave";
  // The stdlib folder found once, as a caller that analyses many recipes does (finding it asks
  // the file system where the executable is).
  static const weave::lang::LoadOptions options = [] {
    weave::lang::LoadOptions o;
    o.stdlib_dir = weave::lang::stdlib_dir();
    return o;
  }();
  try {
    (void)weave::lang::analyze_text(name, weave::fuzz::text_of(data, size), options);
  } catch (const weave::diag::UserError&) {
  }
  return 0;
}
