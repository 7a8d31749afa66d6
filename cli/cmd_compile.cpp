// `weave compile`: placeholder until its issue lands.
#include "command.hpp"

namespace weave::cli {

void register_compile(Registry& r) {
  r.add("compile", "(not built yet)", [] { return static_cast<int>(internal); });
}

}  // namespace weave::cli
