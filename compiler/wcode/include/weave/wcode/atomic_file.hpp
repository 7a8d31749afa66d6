// Writing output files atomically: readers see the old file or the whole new one, never a torn one.
#pragma once

#include <string>
#include <string_view>

namespace weave::wcode {

/// Writes `bytes` to `path` via a temporary file in the same directory, flushed to disk
/// and then renamed over `path`. The new file gets the usual 0666 & ~umask permissions.
/// On any failure the temporary is removed, `path` is left as it was, and
/// lang::UserError("cannot write PATH: reason") is thrown.
void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace weave::wcode
