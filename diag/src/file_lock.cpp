// A file that may be missing read through read_input, and the advisory lock beside a state file (POSIX).
#include "weave/diag/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::diag {

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw UserError(fmt::format("cannot {} {}: {}", what, path, std::strerror(errno)));
}

}  // namespace

bool read_file_if_exists(const std::string& path, std::string& text, InputKind kind) {
  return read_input_if_exists(path, kind, text);
}

FileLock::FileLock(const std::string& path, const std::string& what) {
  const std::string target = resolve_links(path);
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return;  // a device: nothing to replace or share
  const std::string lock = target + ".lock";
  for (int attempt = 0;; ++attempt) {
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("create the lock file", lock);
    while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      std::string holder;
      char buf[32] = {};
      if (err == EWOULDBLOCK) {
        const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
        if (n > 0) holder = std::string(buf, static_cast<std::size_t>(n));
        while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      }
      ::close(fd_);
      fd_ = -1;
      if (err != EWOULDBLOCK) {
        errno = err;
        fail("lock", lock);
      }
      throw UserError(fmt::format("{} {} is in use by another weave process (pid {}); wait for it to finish or "
                                  "stop it first (lock {})",
                                  what, path, holder.empty() ? "unknown" : holder, lock));
    }
    // The holder before us may have removed the file between our open() and flock(): then
    // we hold a lock on a file nobody else can find. Take the one on disk instead.
    struct stat mine {}, now {};
    if (::fstat(fd_, &mine) == 0 && ::stat(lock.c_str(), &now) == 0 && mine.st_dev == now.st_dev &&
        mine.st_ino == now.st_ino)
      break;
    ::close(fd_);
    fd_ = -1;
    if (attempt >= 100) {
      errno = EAGAIN;
      fail("lock", lock);
    }
  }
  lock_path_ = lock;
  const std::string pid = fmt::format("{}\n", ::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t n = ::pwrite(fd_, pid.data(), pid.size(), 0);
    (void)n;  // the pid is informative only; the lock is what protects
  }
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that no one can lock this file after we let go of it.
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

}  // namespace weave::diag
