// Fuzz target `knit`: the .knit chart reader, then the knitting rules and the writer on what it accepts.
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace weave;
  wcode::KnitFile file;
  try {
    file = wcode::parse_knit(std::make_shared<const diag::SourceFile>("fuzz.knit", fuzz::text_of(data, size)));
  } catch (const diag::UserError&) {
    return 0;
  }
  const auto check = wcode::check_knit(file.map);
  (void)wcode::knit_diagnostics(check, file).str();
  // What was read writes back to a chart that reads as the same map.
  const std::string again = wcode::write_knit(file.map, "round trip");
  if (!(wcode::parse_knit(std::make_shared<const diag::SourceFile>("again.knit", again)).map == file.map)) std::abort();
  return 0;
}
