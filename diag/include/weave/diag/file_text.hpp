// Input files read for their text (profiles, state files, pin maps), and plain words for what is wrong in them.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace weave::diag {

/// The whole file at `path`. Throws UserError in plain words: "cannot read <what> PATH: it is
/// a folder, not a file", "... it does not exist", or the system's reason.
std::string read_input_file(const std::string& path, const std::string& what);

/// At most `max` bytes of `text` from byte `at`, in double quotes, with control and non-ASCII
/// bytes escaped (\n, \t, \x7f) and "..." when cut: safe to print whatever the file holds.
std::string escaped_excerpt(std::string_view text, std::size_t at, std::size_t max = 24);

/// Why `text` is not JSON, for a parser that stopped at byte offset `byte` (nlohmann's
/// parse_error::byte, 1-based): "the file is empty", "it holds binary data, not JSON text
/// (begins "\x7fELF...")" or "not valid JSON at line L, column C, near "..."" -- never the
/// parser's own message.
std::string json_syntax_problem(std::string_view text, std::size_t byte);

}  // namespace weave::diag
