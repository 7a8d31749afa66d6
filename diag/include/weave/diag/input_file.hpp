// A regular input file read in parts (pread) after read_input()'s checks: for inputs too large to hold whole.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "weave/diag/read_input.hpp"

namespace weave::diag {

/// A regular file opened as read_input() opens it (the same checks, the same errors), to be read
/// in parts instead of whole: a large mesh is read 64 KiB at a time on each core, never held
/// whole. Move-only; closes the file when it goes.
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
  std::uint64_t size() const { return size_; }
  /// Reads up to `n` bytes at `offset` into `to` and returns how many: fewer than asked only at the
  /// file's end (a file cut short while it is read ends there). Thread-safe (pread). Throws a
  /// UserError located at the path when the system refuses the read.
  std::size_t read_at(std::uint64_t offset, char* to, std::size_t n) const;

 private:
  InputFile(std::string path, InputKind kind, int fd, std::uint64_t size) : path_(std::move(path)), kind_(kind), fd_(fd), size_(size) {}
  std::string path_;
  InputKind kind_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

}  // namespace weave::diag
