// `weave run`: placeholder until its issue lands.
#include "command.hpp"

namespace weave::cli {

void register_run(Registry& r) {
  r.add("run", "(not built yet)", [] { return static_cast<int>(internal); });
}

}  // namespace weave::cli
