// Test helper: the command weave prints for the operator to type ("continue with:"), split into words as a shell would.
#pragma once

#include <string>
#include <vector>

namespace weave::test {

/// The words of a command line as weave prints it (words separated by spaces, '...' quoted, a backslash escaping one character).
inline std::vector<std::string> shell_words(const std::string& line) {
  std::vector<std::string> words;
  std::string w;
  bool in_word = false, quoted = false, escaped = false;
  for (const char c : line) {
    if (escaped) {
      w += c;
      escaped = false;
    } else if (!quoted && c == '\\') {
      escaped = in_word = true;
    } else if (quoted) {
      if (c == '\'') quoted = false;
      else w += c;
    } else if (c == '\'') {
      quoted = in_word = true;
    } else if (c == ' ') {
      if (in_word) words.push_back(w);
      w.clear();
      in_word = false;
    } else {
      w += c;
      in_word = true;
    }
  }
  if (in_word) words.push_back(w);
  return words;
}

/// The command weave printed after "continue with:" (on the next line, indented), or "".
inline std::string printed_command(const std::string& err) {
  const std::size_t at = err.rfind("continue with:\n  ");
  if (at == std::string::npos) return "";
  const std::size_t from = at + std::string("continue with:\n  ").size();
  return err.substr(from, err.find('\n', from) - from);
}

}  // namespace weave::test
