// Input files for the readers: directories are refused before reading.
#include "weave/wcode/load_source.hpp"

#include <filesystem>

namespace weave::wcode {

lang::SourcePtr load_source(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw lang::UserError(
        lang::Diagnostic::at(lang::Severity::error, lang::Location{path, 0, 0}, "is a directory, not a file"));
  return lang::SourceFile::load(path);
}

}  // namespace weave::wcode
