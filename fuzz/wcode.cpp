// Fuzz target `wcode`: the W-code reader and validator (`weave check`), and the writer on what it accepts.
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/wcode_reader.hpp"
#include "weave/wcode/wcode_writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace weave;
  const diag::SourceFile src("fuzz.wcode", fuzz::text_of(data, size));
  const auto result = wcode::check_wcode(src);  // never throws for bad input
  (void)result.diagnostics.str();
  if (!result.ok()) return 0;
  // An accepted program writes back to W-code that is accepted again.
  const diag::SourceFile again("again.wcode", wcode::write_wcode(result.program));
  if (!wcode::check_wcode(again).ok()) std::abort();
  return 0;
}
