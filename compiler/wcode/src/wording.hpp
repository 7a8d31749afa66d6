// Private helper: counts and row spans in messages, singular or plural ("1 row", "rows 2-5").
#pragma once

#include <string>

#include <fmt/core.h>

namespace weave::wcode::detail {

/// "1 warp", "3 warps": `n` and the noun, plural unless n == 1.
inline std::string count(long long n, const char* noun) {
  return fmt::format("{} {}{}", n, noun, n == 1 ? "" : "s");
}

/// "row 4" when lo == hi, else "rows 2-5".
inline std::string span(const char* noun, int lo, int hi) {
  return lo == hi ? fmt::format("{} {}", noun, lo) : fmt::format("{}s {}-{}", noun, lo, hi);
}

}  // namespace weave::wcode::detail
