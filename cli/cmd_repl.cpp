// `weave repl`: placeholder until its issue lands.
#include "command.hpp"

namespace weave::cli {

void register_repl(Registry& r) {
  r.add("repl", "(not built yet)", [] { return static_cast<int>(internal); });
}

}  // namespace weave::cli
