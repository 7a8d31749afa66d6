// Private helper: counts and row spans in messages, singular or plural ("1 row", "rows 2-5").
#pragma once

#include <string>

#include <fmt/core.h>

#include "weave/diag/numbers.hpp"

namespace weave::wcode::detail {

/// "1 warp", "3 warps": the one formatter of counts (weave/diag/numbers.hpp).
using diag::count;

/// "row 4" when lo == hi, else "rows 2-5".
inline std::string span(const char* noun, int lo, int hi) {
  return lo == hi ? fmt::format("{} {}", noun, lo) : fmt::format("{}s {}-{}", noun, lo, hi);
}

}  // namespace weave::wcode::detail
