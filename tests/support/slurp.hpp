// A whole file as text, for the tests that read what they (or the tool) wrote.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace weave::test {

/// The bytes of `path`; "" when it cannot be opened (a test then fails on the text it checks).
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace weave::test
