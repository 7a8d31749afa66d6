// Fuzz target `journal`: the crash-safe job journal's reader (`weave run --resume`).
// Each input is read as the caller does without and with a known step count.
#include <cstdint>
#include <optional>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/runtime/journal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace weave;
  static const std::string sha(64, '0');  // the seeds' (forged) W-code hash
  const std::string path = fuzz::write_scratch("job.journal", data, size);
  for (std::optional<std::size_t> steps : {std::optional<std::size_t>{}, std::optional<std::size_t>{12}}) {
    try {
      const auto c = runtime::Journal::read(path, sha, steps);
      if (c.in_flight && c.done.count(*c.in_flight)) std::abort();
    } catch (const diag::UserError&) {
    }
  }
  return 0;
}
