// Fuzz target `recipe`: .weave text through the front end (parse and analyse, imports included; no geometry).
#include <cstdint>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/lang/front_end.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Named inside tests/data/lang/good, so that the seeds' relative imports resolve.
  static const std::string name = std::string(WEAVE_FUZZ_RECIPE_DIR) + "/fuzz-input.weave";
  try {
    (void)weave::lang::analyze_text(name, weave::fuzz::text_of(data, size));
  } catch (const weave::diag::UserError&) {
  }
  return 0;
}
