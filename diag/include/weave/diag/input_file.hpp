// A regular input file read in parts (pread) after read_input()'s checks: for inputs too large to hold whole.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "weave/diag/read_input.hpp"

namespace weave::diag {

/// What tells one version of a file from another without reading it (its fstat): size in
/// bytes, modification time in ns, inode and device.
struct FileStamp {
  std::uint64_t size = 0;
  long long mtime_ns = 0;
  std::uint64_t inode = 0, device = 0;
  bool operator==(const FileStamp&) const = default;
};

/// A regular file opened as read_input() opens it (the same checks, the same errors), to be read
/// in parts instead of whole: a large mesh is read 64 KiB at a time on each core, never held
/// whole. Move-only; closes the file when it goes. Only the bytes it had when opened are read; a
/// file that changes while it is read (an exporter still writing or truncating it) is refused as
/// read_input() refuses it: a read that ends before that size throws at once, and
/// check_unchanged(), after the last read, finds the rest (docs/runtime.md, "Input files").
class InputFile {
 public:
  /// The regular file at `path`, or nothing when it is a stream ("-", a pipe or FIFO: read_input()
  /// reads those; a FIFO is not even opened, so a writer waiting at it goes on waiting for
  /// read_input's open). Throws read_input()'s UserErrors (missing, a folder, a device, larger than
  /// `kind`'s limit, the system's refusal).
  static std::optional<InputFile> open_regular(const std::string& path, InputKind kind);
  InputFile(InputFile&& o) noexcept;
  InputFile& operator=(InputFile&& o) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  /// The file's size when it was opened, in bytes.
  std::uint64_t size() const { return stamp_.size; }
  /// Reads up to `n` bytes at `offset` into `to` and returns how many: fewer than asked only at
  /// size(), the end the file had when opened. Thread-safe (pread). Throws a UserError located at
  /// the path when the system refuses the read, or "PATH: error: the file changed while it was
  /// read (N bytes at open, M read); read it again when the program writing it has finished" when
  /// the file now ends before size().
  std::size_t read_at(std::uint64_t offset, char* to, std::size_t n) const;
  /// After the last read: throws that same UserError when the file's fstat differs from the one at
  /// open (its size, mtime or inode: it grew, or was written meanwhile); M is the furthest byte
  /// read, and ", K now" follows when the size now is neither. A reader that stopped early (at a
  /// bad line) calls it too, before wording the error.
  void check_unchanged() const;

 private:
  InputFile(std::string path, InputKind kind, int fd, FileStamp stamp) : path_(std::move(path)), kind_(kind), fd_(fd), stamp_(stamp) {}
  void note_reached(std::uint64_t end) const;
  std::string path_;
  InputKind kind_;
  int fd_ = -1;
  FileStamp stamp_;
  mutable std::atomic<std::uint64_t> reached_{0};  // the furthest byte read (reads run on several cores)
};

}  // namespace weave::diag
