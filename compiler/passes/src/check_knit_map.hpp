// Internal: the knitting-map rules as a postcondition check (until weave::wcode's validator is shared).
#pragma once

#include <string>

#include "weave/wcode/knit_map.hpp"

namespace weave::compiler::detail {

/// Empty when K keeps rules 1-4 and the white/gray rule; otherwise the first broken rule
/// with its 1-based row/column.
std::string knit_map_violation(const wcode::KnitMap& K);

}  // namespace weave::compiler::detail
