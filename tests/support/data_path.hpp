// Test data lookup: every test reads its files through these helpers.
#pragma once

#include <string>

namespace weave::test {

/// Absolute path of `rel` under tests/data/ (e.g. "acceptance/knit/sample1.knit").
inline std::string data_path(const std::string& rel) { return std::string(WEAVE_TEST_DATA_DIR) + "/" + rel; }

/// Absolute path of `rel` under the repository root (e.g. "examples/hemisphere.weave").
inline std::string source_path(const std::string& rel) { return std::string(WEAVE_SOURCE_ROOT) + "/" + rel; }

/// The built `weave` executable, for end-to-end tests.
inline std::string weave_exe() { return std::string(WEAVE_EXE); }

}  // namespace weave::test
