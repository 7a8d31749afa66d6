// `weave check`: placeholder until its issue lands.
#include "command.hpp"

namespace weave::cli {

void register_check(Registry& r) {
  r.add("check", "(not built yet)", [] { return static_cast<int>(internal); });
}

}  // namespace weave::cli
