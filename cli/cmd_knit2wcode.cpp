// `weave knit2wcode`: placeholder until its issue lands.
#include "command.hpp"

namespace weave::cli {

void register_knit2wcode(Registry& r) {
  r.add("knit2wcode", "(not built yet)", [] { return static_cast<int>(internal); });
}

}  // namespace weave::cli
