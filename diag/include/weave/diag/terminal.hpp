// Whether a stream may get terminal control codes (colour, in-place redraw).
#pragma once

namespace weave::diag {

/// True when `fd` is a terminal that understands ANSI codes: it is a tty, TERM is set and not
/// "dumb". Off a terminal, under TERM=dumb or with TERM unset, no escape codes are written.
bool ansi_terminal(int fd);

/// True when colour may be used on `fd`: ansi_terminal(fd) and NO_COLOR unset or empty
/// (https://no-color.org).
bool colour_allowed(int fd);

}  // namespace weave::diag
