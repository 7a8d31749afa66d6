// Fuzz target `state`: the simulator's machine state file (`--state FILE`), and its writer on what it accepts.
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/hal/state.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace weave;
  hal::MachineState s;
  try {
    s = hal::state_from_json(fuzz::text_of(data, size), "fuzz.state");
  } catch (const diag::UserError&) {
    return 0;
  }
  // An accepted state writes back to a file that reads as the same state.
  const auto again = hal::state_from_json(hal::to_json(s), "again.state");
  if (again.warps != s.warps || again.solenoids != s.solenoids || again.lifted != s.lifted ||
      again.last != s.last || again.motions != s.motions)
    std::abort();
  return 0;
}
