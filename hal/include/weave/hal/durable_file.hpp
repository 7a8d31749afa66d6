// Durable file replacement: what a machine's non-volatile memory is to the simulator.
#pragma once

#include <string>

namespace weave::hal {

/// Replaces `path` with `text` atomically: writes `path.tmp`, fsyncs it, renames it over
/// `path` and fsyncs the directory. A crash leaves either the old or the new content.
/// Throws lang::UserError naming the path when the file system refuses.
void write_file_atomic(const std::string& path, const std::string& text);

/// The whole file, or nullopt-like empty flag: returns false when `path` does not exist.
/// Throws lang::UserError when it exists but cannot be read.
bool read_file_if_exists(const std::string& path, std::string& text);

/// An exclusive advisory lock (flock) on `path`, held for the object's lifetime (and
/// released by the kernel when the process dies). The lock is taken on the companion file
/// `path.lock` (created if needed, never removed), because `path` itself may be replaced by
/// rename (state files) and because the lock file records the holder's pid. Throws
/// lang::UserError "<what> <path> is in use by another weave process (pid N)" when held.
class FileLock {
public:
  FileLock(const std::string& path, const std::string& what);
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

private:
  int fd_ = -1;
};

}  // namespace weave::hal
