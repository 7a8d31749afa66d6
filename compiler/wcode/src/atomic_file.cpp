// Atomic file output: temp file in the target's directory, fsync, rename.
#include "weave/wcode/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <fmt/core.h>

#include "weave/lang/diagnostics.hpp"

namespace weave::wcode {

namespace {

[[noreturn]] void fail(const std::string& path, int err) {
  throw lang::UserError(lang::Diagnostic::at(lang::Severity::error, lang::Location{path, 0, 0},
                                             fmt::format("cannot write file: {}", std::strerror(err))));
}

void write_all(int fd, std::string_view bytes, const std::string& path, const std::string& tmp) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      int err = errno;
      ::close(fd);
      if (!tmp.empty()) ::unlink(tmp.c_str());
      fail(path, err);
    }
    done += static_cast<std::size_t>(n);
  }
}

// Devices and pipes (/dev/null, /dev/stdout, a FIFO) cannot be replaced by a rename,
// and must not be: they are written in place.
void write_in_place(const std::string& path, std::string_view bytes) {
  int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) fail(path, errno);
  write_all(fd, bytes, path, {});
  if (::close(fd) != 0) fail(path, errno);
}

}  // namespace

void write_file_atomic(const std::string& given, std::string_view bytes) {
  static std::atomic<unsigned> counter{0};
  if (given.empty()) fail(given, ENOENT);
  std::string path = given;
  struct stat st {};
  const bool exists = ::stat(given.c_str(), &st) == 0;
  if (exists) {
    if (S_ISDIR(st.st_mode)) fail(given, EISDIR);
    if (!S_ISREG(st.st_mode)) return write_in_place(given, bytes);
    // Replace the file a symlink points at, not the link.
    if (char* real = ::realpath(given.c_str(), nullptr)) {
      path = real;
      std::free(real);
    }
  }
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.empty()) fail(given, EISDIR);

  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = fmt::format("{}.{}.tmp.{}.{}", dir, base, static_cast<long>(::getpid()), counter.fetch_add(1));
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail(given, errno);
  }
  if (fd < 0) fail(given, EEXIST);

  if (exists) (void)::fchmod(fd, st.st_mode & 07777);  // keep the permissions of the file replaced
  write_all(fd, bytes, given, tmp);
  if (::fsync(fd) != 0) {
    int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(given, err);
  }
  if (::close(fd) != 0) {
    int err = errno;
    ::unlink(tmp.c_str());
    fail(given, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    int err = errno;
    ::unlink(tmp.c_str());
    fail(given, err);
  }
}

}  // namespace weave::wcode
