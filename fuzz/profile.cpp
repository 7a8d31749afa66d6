// Fuzz target `profile`: the machine profile loader (`--profile FILE.json`), then the estimate it feeds.
#include <cstdint>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/hal/profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace weave;
  const std::string path = fuzz::write_scratch("profile.json", data, size);
  try {
    hal::Profile p = hal::Profile::load(path);
    (void)p.estimate_s({{true, 1}, {false, 2}, {false, 0}}, 1, p.stitch_height_mm);  // rows: 1, 2 and no C lines releasing
    p.set_phases(p.phases());
  } catch (const diag::UserError&) {
  }
  return 0;
}
