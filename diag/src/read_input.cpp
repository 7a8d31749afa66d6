// Input files through one reader: judged by type before reading, read up to a size limit per kind.
#include "weave/diag/read_input.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <functional>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"
#include "weave/diag/input_file.hpp"

namespace weave::diag {

namespace testing {
std::uint64_t input_limit_override = 0;
std::function<void()> after_chunk;
}  // namespace testing

namespace {

constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;

// Why the kernel refused to look at `path` (errno `err`), in plain words.
std::string os_reason(int err) {
  switch (err) {
    case ENAMETOOLONG: return "the name is too long";
    case ENOTDIR: return "a part of the path is a file, not a folder";
    case ELOOP: return "its symbolic links go round in a loop";
    default: return std::strerror(err);
  }
}

// The type check shared by input_problem() and the open descriptor: "" when `st` may be read.
std::string type_problem(const struct stat& st) {
  if (S_ISREG(st.st_mode) || S_ISFIFO(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "it is a folder, not a file";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "it is a device, not a file; give a file";
  return "it is not a regular file (a socket?); give a file";
}

std::string size_words(std::uint64_t bytes) {
  if (bytes >= kMiB) return fmt::format("{} MiB", bytes / kMiB);
  return fmt::format("{} bytes", bytes);
}

[[noreturn]] void refuse(const std::string& path, InputKind kind, const std::string& why) {
  throw UserError(Diagnostic::at(Severity::error, Location{path == "-" ? "<stdin>" : path, 0, 0},
                                 fmt::format("cannot read {}: {}", input_name(kind), why)));
}

// The error for a regular file that changed while it was read: `at_open` bytes when opened,
// `read` read, `now` bytes now.
[[noreturn]] void changed(const std::string& path, std::uint64_t at_open, std::uint64_t read, std::uint64_t now) {
  throw UserError(Diagnostic::at(
      Severity::error, Location{path, 0, 0},
      fmt::format("the file changed while it was read ({} bytes at open, {} read{}); read it again when the program "
                  "writing it has finished",
                  at_open, read, now != read && now != at_open ? fmt::format(", {} now", now) : std::string())));
}

// How far read_bounded() reads a descriptor.
enum class Upto {
  end,      // to its end (a stream, or a regular file judged by check_unchanged() after)
  at_open,  // its first `at_open` bytes, its size when opened (a journal: what is appended meanwhile is left)
};

// Reads `fd` into `text` as far as `upto` says, refusing more than `limit` bytes. `at_open`: the
// size of a regular file when opened (within the limit, checked then), so that one growing past
// the limit while read is refused as changed, not as too large, and one that ends before it
// (Upto::at_open: cut short while read) is refused as changed; -1 for a stream (Upto::end only).
void read_bounded(int fd, const std::string& path, InputKind kind, std::uint64_t limit, std::string& text,
                  long long at_open = -1, Upto upto = Upto::end) {
  char buf[65536];
  const auto size_now = [&](std::uint64_t otherwise) {
    struct stat now {};
    return ::fstat(fd, &now) == 0 ? static_cast<std::uint64_t>(now.st_size) : otherwise;
  };
  for (;;) {
    std::size_t want = sizeof buf;
    if (upto == Upto::at_open) {
      const auto wanted = static_cast<std::uint64_t>(at_open);
      if (text.size() >= wanted) return;
      want = static_cast<std::size_t>(std::min<std::uint64_t>(want, wanted - text.size()));
    }
    const ssize_t n = ::read(fd, buf, want);
    if (n < 0) {
      if (errno == EINTR) continue;
      refuse(path, kind, std::strerror(errno));
    }
    if (n == 0) {
      if (upto == Upto::at_open) changed(path, static_cast<std::uint64_t>(at_open), text.size(), size_now(text.size()));
      return;
    }
    const std::uint64_t read = text.size() + static_cast<std::size_t>(n);
    if (read > limit) {
      if (at_open >= 0) changed(path, static_cast<std::uint64_t>(at_open), read, size_now(read));
      refuse(path, kind, fmt::format("it goes on past the {} a {} may be", size_words(limit), input_name(kind)));
    }
    text.append(buf, static_cast<std::size_t>(n));
    if (testing::after_chunk) testing::after_chunk();
  }
}

// What tells one version of a file from another without reading it: the descriptor's fstat.
FileStamp stamp_of(const struct stat& st) {
  return FileStamp{static_cast<std::uint64_t>(st.st_size), st.st_mtim.tv_sec * 1'000'000'000LL + st.st_mtim.tv_nsec,
                   static_cast<std::uint64_t>(st.st_ino), static_cast<std::uint64_t>(st.st_dev)};
}

// Refuses the regular file open at `fd` (`at_open` its stamp when opened) when it changed while it
// was read: its fstat now differs (size, mtime, inode), or the `read` bytes are not the size it had.
// A file that had 0 bytes at open and still has (a /proc file) is taken as read.
void check_unchanged(int fd, const std::string& path, const FileStamp& at_open, std::uint64_t read) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    if (read != at_open.size) changed(path, at_open.size, read, read);
    return;
  }
  const FileStamp now = stamp_of(st);
  if (now == at_open && (read == at_open.size || at_open.size == 0)) return;
  changed(path, at_open.size, read, now.size);
}

}  // namespace

std::string_view input_name(InputKind kind) {
  switch (kind) {
    case InputKind::recipe: return "recipe";
    case InputKind::mesh: return "mesh";
    case InputKind::chart: return "knitting chart";
    case InputKind::wcode: return "W-code";
    case InputKind::report: return "compile report";
    case InputKind::profile: return "machine profile";
    case InputKind::pin_map: return "pin map";
    case InputKind::state: return "state file";
    case InputKind::journal: return "journal";
  }
  return "input";
}

std::uint64_t input_limit(InputKind kind) {
  if (testing::input_limit_override) return testing::input_limit_override;
  switch (kind) {
    case InputKind::recipe: return 16 * kMiB;
    case InputKind::mesh: return 2048 * kMiB;
    case InputKind::chart:
    case InputKind::wcode:
    case InputKind::journal: return 1024 * kMiB;
    case InputKind::report:
    case InputKind::profile:
    case InputKind::pin_map:
    case InputKind::state: return 64 * kMiB;
  }
  return 16 * kMiB;
}

InputProblem input_problem(const std::string& path) {
  InputProblem p;
  if (path == "-") return p;
  if (path.empty()) {
    p.why = "the name is empty";
  } else if (path.find('\0') != std::string::npos) {
    p.why = "the name contains a NUL byte";
  } else if (path.size() >= PATH_MAX) {
    p.why = fmt::format("the name is too long ({} characters)", path.size());
  } else {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      if (errno == ENOENT) p.missing = true;
      else p.why = os_reason(errno);
    } else {
      p.why = type_problem(st);
    }
  }
  return p;
}

namespace {

// `path` opened (open(2) `flags` besides O_RDONLY | O_CLOEXEC) and judged as an input of `kind`
// (type, size limit), its descriptor and stat in `fd` and `st`; false when it does not exist. The
// caller closes `fd`.
bool open_judged(const std::string& path, InputKind kind, std::uint64_t limit, int flags, int& fd, struct stat& st) {
  if (const InputProblem p = input_problem(path)) {
    if (p.missing) return false;
    refuse(path, kind, p.why);
  }
  fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) {
    if (errno == ENOENT) return false;
    refuse(path, kind, os_reason(errno));
  }
  // Judged again on what was opened: the path may have changed since input_problem().
  std::string why;
  if (::fstat(fd, &st) != 0) why = std::strerror(errno);
  else why = type_problem(st);
  if (why.empty() && S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > limit)
    why = fmt::format("it is {}, more than the {} a {} may be", size_words(static_cast<std::uint64_t>(st.st_size)),
                      size_words(limit), input_name(kind));
  if (!why.empty()) {
    ::close(fd);
    refuse(path, kind, why);
  }
  return true;
}

}  // namespace

bool read_input_if_exists(const std::string& path, InputKind kind, std::string& text) {
  const std::uint64_t limit = input_limit(kind);
  std::string out;
  if (path == "-") {
    read_bounded(STDIN_FILENO, path, kind, limit, out);
    text = std::move(out);
    return true;
  }
  int fd = -1;
  struct stat st {};
  if (!open_judged(path, kind, limit, 0, fd, st)) return false;
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  if (S_ISREG(st.st_mode)) out.reserve(static_cast<std::size_t>(st.st_size));
  if (S_ISREG(st.st_mode) && kind == InputKind::journal) {
    // A journal only grows, one record a line, and is read while a run appends to it (a
    // watcher, `--resume` after the run stopped): its bytes at open are a consistent prefix
    // (a record cut short there is the journal's torn tail), so those are read and what is
    // appended meanwhile is left for the next read. Only a journal cut short while read is refused.
    read_bounded(fd, path, kind, limit, out, static_cast<long long>(st.st_size), Upto::at_open);
  } else {
    read_bounded(fd, path, kind, limit, out, S_ISREG(st.st_mode) ? static_cast<long long>(st.st_size) : -1);
    if (S_ISREG(st.st_mode)) check_unchanged(fd, path, stamp_of(st), out.size());
  }
  text = std::move(out);
  return true;
}

std::optional<InputFile> InputFile::open_regular(const std::string& path, InputKind kind) {
  if (path == "-") return std::nullopt;
  // A FIFO is not opened here at all: an open, even a non-blocking one, lets a writer waiting in
  // its own open go, and one that writes before read_input opens the FIFO again (no reader there)
  // dies of SIGPIPE, leaving read_input waiting for a writer that never comes.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode)) return std::nullopt;
  int fd = -1;
  // Non-blocking for a path that became a FIFO since: its open would wait for a writer, and
  // read_input (which reads it) would then wait for another.
  if (!open_judged(path, kind, input_limit(kind), O_NONBLOCK, fd, st)) refuse(path, kind, "it does not exist");
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return std::nullopt;
  }
  // A regular file's reads block as read_input's do (a file system that honours O_NONBLOCK, as
  // some FUSE ones may, would otherwise refuse a read with EAGAIN).
  if (const int fl = ::fcntl(fd, F_GETFL); fl >= 0) ::fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
  return InputFile(path, kind, fd, stamp_of(st));
}

InputFile::InputFile(InputFile&& o) noexcept
    : path_(std::move(o.path_)), kind_(o.kind_), fd_(o.fd_), stamp_(o.stamp_), reached_(o.reached_.load()) {
  o.fd_ = -1;
}

InputFile& InputFile::operator=(InputFile&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_), kind_ = o.kind_, fd_ = o.fd_, stamp_ = o.stamp_;
    reached_ = o.reached_.load();
    o.fd_ = -1;
  }
  return *this;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t InputFile::read_at(std::uint64_t offset, char* to, std::size_t n) const {
  // The file as it was at open: bytes beyond its size then are not read (check_unchanged() finds them).
  n = static_cast<std::size_t>(std::min<std::uint64_t>(n, offset < stamp_.size ? stamp_.size - offset : 0));
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd_, to + got, n - got, static_cast<off_t>(offset + got));
    if (r < 0) {
      if (errno == EINTR) continue;
      refuse(path_, kind_, std::strerror(errno));
    }
    // The end before the size at open: the file was cut short (truncated, or being rewritten) since.
    if (r == 0) {
      struct stat st {};
      changed(path_, stamp_.size, offset + got,
              ::fstat(fd_, &st) == 0 ? static_cast<std::uint64_t>(st.st_size) : offset + got);
    }
    got += static_cast<std::size_t>(r);
  }
  note_reached(offset + got);
  if (testing::after_chunk) testing::after_chunk();
  return got;
}

void InputFile::note_reached(std::uint64_t end) const {
  std::uint64_t was = reached_.load(std::memory_order_relaxed);
  while (was < end && !reached_.compare_exchange_weak(was, end, std::memory_order_relaxed)) {
  }
}

void InputFile::check_unchanged() const {
  // A read that ended before size() threw already; a reader may stop early (at a bad line).
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && stamp_of(st) != stamp_) changed(path_, stamp_.size, reached_.load(), static_cast<std::uint64_t>(st.st_size));
}

std::string read_input(const std::string& path, InputKind kind) {
  std::string text;
  if (!read_input_if_exists(path, kind, text)) refuse(path, kind, "it does not exist");
  return text;
}

}  // namespace weave::diag
