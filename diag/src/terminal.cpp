// Terminal capability checks: isatty, TERM, NO_COLOR.
#include "weave/diag/terminal.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace weave::diag {

bool ansi_terminal(int fd) {
  if (::isatty(fd) == 0) return false;
  const char* term = std::getenv("TERM");
  return term && *term && std::strcmp(term, "dumb") != 0;
}

bool colour_allowed(int fd) {
  const char* no = std::getenv("NO_COLOR");
  return ansi_terminal(fd) && !(no && *no);
}

}  // namespace weave::diag
