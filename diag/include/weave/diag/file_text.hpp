// Plain words for what is wrong in an input file's text: escaped excerpts, JSON syntax problems.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace weave::diag {

/// At most `max` bytes of `text` from byte `at`, in double quotes, with control and non-ASCII
/// bytes escaped (\n, \t, \x7f) and "..." when cut: safe to print whatever the file holds.
std::string escaped_excerpt(std::string_view text, std::size_t at, std::size_t max = 24);

/// Why `text` is not JSON, for a parser that stopped at byte offset `byte` (nlohmann's
/// parse_error::byte, 1-based): "the file is empty", "it holds binary data, not JSON text
/// (begins "\x7fELF...")" or "not valid JSON at line L, column C, near "..."" -- never the
/// parser's own message.
std::string json_syntax_problem(std::string_view text, std::size_t byte);

}  // namespace weave::diag
