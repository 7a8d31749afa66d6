// Describing bad input text without the parser's internals: escaped excerpts, JSON syntax problems.
#include "weave/diag/file_text.hpp"

#include <algorithm>

#include <fmt/core.h>

namespace weave::diag {

std::string escaped_excerpt(std::string_view text, std::size_t at, std::size_t max) {
  at = std::min(at, text.size());
  const std::string_view part = text.substr(at, max);
  std::string out = "\"";
  for (const char ch : part) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c == '"' || c == '\\') out += {'\\', ch};
    else if (c < 0x20 || c >= 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += ch;
  }
  out += at + part.size() < text.size() ? "\"..." : "\"";
  return out;
}

std::string json_syntax_problem(std::string_view text, std::size_t byte) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) return "the file is empty";
  // Binary data: a NUL, or many bytes that are neither text nor UTF-8.
  const std::string_view head = text.substr(0, 512);
  std::size_t odd = 0;
  for (const char ch : head) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == 0) odd += head.size();
    else if (c < 0x20 && c != '\n' && c != '\t' && c != '\r') ++odd;
  }
  if (odd * 10 > head.size()) return "it holds binary data, not JSON text (it begins " + escaped_excerpt(text, 0, 16) + ")";
  const std::size_t at = std::min(byte > 0 ? byte - 1 : 0, text.size());
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  if (at >= text.size()) return fmt::format("not valid JSON: it ends too early (at line {})", line);
  return fmt::format("not valid JSON at line {}, column {}, near {}", line, at - line_start + 1, escaped_excerpt(text, at));
}

}  // namespace weave::diag
