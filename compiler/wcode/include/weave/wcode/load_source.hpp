// Loading an input file for the map and W-code readers, with the checks lang::SourceFile::load leaves out.
#pragma once

#include <string>

#include "weave/lang/diagnostics.hpp"

namespace weave::wcode {

/// lang::SourceFile::load, but a directory is refused with "is a directory, not a file"
/// instead of reading as an empty file. Throws lang::UserError.
lang::SourcePtr load_source(const std::string& path);

}  // namespace weave::wcode
