// Writing output files atomically: readers see the old file or the whole new one, never a torn one.
#pragma once

#include <string>
#include <string_view>

namespace weave::wcode {

/// Writes `bytes` to `path` via a temporary file in the same directory, flushed to disk
/// and then renamed over `path`. A new file gets 0666 & ~umask permissions, a replaced
/// one keeps its own.
/// On any failure the temporary is removed, `path` is left as it was, and
/// lang::UserError("PATH: error: cannot write file: reason") is thrown.
/// A symlink is followed (its target is replaced, the link kept). An existing path that
/// is not a regular file (/dev/null, /dev/stdout, a FIFO) cannot be replaced by a rename
/// and is written in place instead; a directory is refused.
void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace weave::wcode
