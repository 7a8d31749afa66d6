// Input files for the readers: directories are refused before reading.
#include "weave/wcode/load_source.hpp"

#include <filesystem>
#include <iostream>
#include <sstream>

namespace weave::wcode {

lang::SourcePtr load_source(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    if (std::cin.bad())
      throw lang::UserError(lang::Diagnostic::at(lang::Severity::error, lang::Location{"<stdin>", 0, 0},
                                                 "cannot read standard input; give the file's name instead of '-'"));
    return std::make_shared<const lang::SourceFile>("<stdin>", ss.str());
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw lang::UserError(
        lang::Diagnostic::at(lang::Severity::error, lang::Location{path, 0, 0}, "is a directory, not a file"));
  return lang::SourceFile::load(path);
}

}  // namespace weave::wcode
