// SourceFile::load() for files that a long-lived process reads again and again (the standard library).
#pragma once

#include <string>

#include "weave/diag/diagnostics.hpp"

namespace weave::diag {

/// SourceFile::load(path, kind), but a regular file read before is returned from memory (the
/// same object) while its device, inode, size and modification time are unchanged, so that
/// the REPL, the language server and the fuzzer do not read and line-index the standard
/// library for every analysis. A file that changed while it was read is not kept; at most 64
/// files are kept. Anything else (a stream, "-", a missing or unreadable file) is read, or
/// refused, exactly as SourceFile::load() does. Thread-safe.
SourcePtr load_source_cached(const std::string& path, InputKind kind = InputKind::recipe);

}  // namespace weave::diag
