// Atomic file output: temp file in the target's directory, fsync, rename.
#include "weave/diag/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <system_error>
#include <thread>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::diag {

namespace testing {
std::function<int(const std::string&)> write_fault;
}  // namespace testing

namespace {

[[noreturn]] void fail(const std::string& path, int err) {
  throw UserError(Diagnostic::at(Severity::error, Location{path, 0, 0},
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

// Waits until `fd`'s data is on disk and closes it; false (errno set, fd closed) on failure.
bool sync_and_close(int fd) {
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    return false;
  }
  return ::close(fd) == 0;
}

// Writes `bytes` to a fresh temporary beside `path` and returns its name. With `keep_open`
// the disk write is only started (sync_file_range) and *fd is left open for sync_and_close,
// so that the flushes of a set of files overlap; else the file is flushed and closed here.
std::string write_temporary(const std::string& given, const std::string& dir, const std::string& base,
                            std::string_view bytes, const struct stat* keep_mode, int* keep_open) {
  static std::atomic<unsigned> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = fmt::format("{}.{}.tmp.{}.{}", dir, base, static_cast<long>(::getpid()), counter.fetch_add(1));
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) fail(given, errno);
  }
  if (fd < 0) fail(given, EEXIST);

  if (keep_mode) (void)::fchmod(fd, keep_mode->st_mode & 07777);  // keep the permissions of the file replaced
  if (testing::write_fault) {
    if (const int err = testing::write_fault(given)) {
      ::close(fd);
      ::unlink(tmp.c_str());
      fail(given, err);
    }
  }
  write_all(fd, bytes, given, tmp);
  if (keep_open) {
    // Errors of the write-out started here are reported by the fsync on this same descriptor.
    (void)::sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
    *keep_open = fd;
    return tmp;
  }
  if (!sync_and_close(fd)) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(given, err);
  }
  return tmp;
}

// Flushes the directory holding `path`, so that a rename into it survives a crash.
void sync_folder(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? std::string(".") : slash == 0 ? std::string("/") : path.substr(0, slash);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

// The folder part of `path` with its '/', or "" for a bare name.
std::string folder_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// The folder holding `path` without a trailing '/': "." for a bare name, "/" at the top.
std::string parent_of(std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  path.resize(slash);
  return path;
}

// Whether `path` itself is a symbolic link (dangling or not).
bool is_link(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

// Runs job(0) .. job(n - 1) on up to `max_threads` threads, this one among them (it runs
// `beside` first), and returns when all are done.
void share_out(std::size_t n, std::size_t max_threads, const std::function<void(std::size_t)>& job,
               const std::function<void()>& beside = [] {}) {
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) job(i);
  };
  std::vector<std::thread> threads;
  try {
    while (threads.size() + 1 < std::min(n, max_threads)) threads.emplace_back(work);
  } catch (const std::system_error&) {
    // No more threads to be had: the ones running and this one share the rest.
  }
  beside();
  work();
  for (std::thread& t : threads) t.join();
}

}  // namespace

std::string resolve_links(const std::string& given) {
  struct stat st {};
  if (::stat(given.c_str(), &st) == 0) {
    // An existing target: the kernel's own resolution (which also knows /dev/stdout ->
    // /proc/self/fd/1 -> a pipe). A device or pipe is then opened through `given` itself.
    if (!S_ISREG(st.st_mode)) return given;
    if (char* real = ::realpath(given.c_str(), nullptr)) {
      std::string path = real;
      std::free(real);
      return path;
    }
    return given;
  }
  // A dangling link (or none): follow it by hand to the file it names.
  std::string path = given;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat link {};
    if (::lstat(path.c_str(), &link) != 0 || !S_ISLNK(link.st_mode)) return path;
    char buf[4096];
    const ssize_t n = ::readlink(path.c_str(), buf, sizeof buf);
    if (n <= 0 || static_cast<std::size_t>(n) >= sizeof buf) return path;
    const std::string target(buf, static_cast<std::size_t>(n));
    // A relative link is relative to the folder holding it.
    path = target[0] == '/' ? target : folder_of(path).append(target);
  }
  return path;  // a loop: the caller's open() reports ELOOP
}

void check_output_path(const std::string& given, bool create_folders, bool append) {
  if (given.empty()) fail(given, ENOENT);
  const std::string path = resolve_links(given);
  // Folders are created along the path as given, never where a link points.
  if (path != given && is_link(given)) create_folders = false;
  const auto refuse = [&](const std::string& why) {
    throw UserError(Diagnostic::at(Severity::error, Location{given, 0, 0}, "cannot write file: " + why));
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) refuse("it is a folder, not a file; give a file name");
    if (!S_ISREG(st.st_mode)) {
      if (::access(path.c_str(), W_OK) != 0) refuse(std::strerror(errno));
      return;  // a device or pipe: written through, in place
    }
    if (append) {  // appended to in place: the file itself must be writable
      if (::access(path.c_str(), W_OK) != 0) refuse(std::strerror(errno));
      return;
    }
  }
  // A new or replaced file appears by a rename in its folder: the folder must be writable.
  std::string dir = parent_of(path);
  for (;;) {
    struct stat ds {};
    if (::stat(dir.c_str(), &ds) == 0) {
      if (!S_ISDIR(ds.st_mode)) refuse(fmt::format("{} is a file, not a folder; choose another path", dir));
      break;
    }
    if (errno == ENOTDIR) refuse(fmt::format("a part of {} is a file, not a folder; choose another path", dir));
    if (errno != ENOENT) refuse(fmt::format("{}: {}", dir, std::strerror(errno)));
    if (!create_folders) {
      if (path != given && is_link(given))
        refuse(fmt::format("it is a symbolic link to {}, and the folder {} does not exist; weave creates no folder "
                           "where a link points: create it, or remove the link",
                           path, dir));
      refuse(fmt::format("the folder {} does not exist; create it first", dir));
    }
    // Created at write time: the first folder up that exists must take it.
    dir = parent_of(dir);
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    refuse(fmt::format("the folder {} is not writable: {}", dir, std::strerror(errno)));
}

void write_file_atomic(const std::string& given, std::string_view bytes) {
  OutputFiles out(false);
  out.stage(given, bytes);
  out.commit();
}

void OutputFiles::stage(const std::string& given, std::string_view bytes) {
  if (given.empty()) fail(given, ENOENT);
  WEAVE_ASSERT(!committed_, "OutputFiles::stage after commit");
  // Replace the file a symlink points at (or create it, for a dangling link), not the link.
  const std::string path = resolve_links(given);
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) fail(given, EISDIR);
  const std::string dir = folder_of(path);
  const std::string base = path.substr(dir.size());
  if (base.empty()) fail(given, EISDIR);

  // One file named twice (directly, through "./" or a link) would keep only the last bytes.
  const auto canonical = [](const std::string& p) {
    std::error_code ec;
    auto c = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
    return ec ? p : c.lexically_normal().string();
  };
  std::string key = canonical(path);
  for (const Staged& s : staged_) {
    if (s.key == key)
      throw UserError(Diagnostic::at(
          Severity::error, Location{given, 0, 0},
          fmt::format("this file is also the output {}; give each output its own name", s.given)));
  }

  if (exists && !S_ISREG(st.st_mode)) {
    staged_.push_back({given, path, std::move(key), {}, std::string(bytes), -1});
    return;
  }
  if (create_folders_ && !dir.empty() && !(path != given && is_link(given))) {
    // Create the missing folders outermost first, remembering them for a rollback.
    std::vector<std::string> missing;
    for (std::string d = dir; !d.empty() && d != "/";) {
      while (d.size() > 1 && d.back() == '/') d.pop_back();
      struct stat ds {};
      if (::stat(d.c_str(), &ds) == 0) break;
      missing.push_back(d);
      d = folder_of(d);
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (::mkdir(it->c_str(), 0777) != 0 && errno != EEXIST) {
        const int err = errno;
        throw UserError(
            Diagnostic::at(Severity::error, Location{given, 0, 0},
                                 fmt::format("cannot create the folder {}: {}{}", *it, std::strerror(err),
                                             err == ENOTDIR || err == EEXIST
                                                 ? "; a file is in the way: choose another path"
                                                 : "")));
      }
      created_folders_.push_back(*it);
    }
  }
  std::string tmp;
  int fd = -1;
  std::size_t unsynced = 0;
  for (const Staged& s : staged_) unsynced += s.fd >= 0;
  try {
    tmp = write_temporary(given, dir, base, bytes, exists ? &st : nullptr, unsynced < kMaxUnsynced ? &fd : nullptr);
  } catch (const UserError& e) {
    struct stat ds {};
    if (dir.empty() || ::stat(dir.c_str(), &ds) == 0) throw;
    const int why = errno;
    const std::string folder = dir.substr(0, dir.size() - 1);
    Diagnostics d = e.diagnostics();
    if (why == ENOENT && path != given && is_link(given))
      d.note(Location{given, 0, 0}, fmt::format("it is a symbolic link to {}, and the folder {} does not exist; weave "
                                                "creates no folder where a link points: create it, or remove the link",
                                                path, folder));
    else if (why == ENOENT)
      d.note(Location{given, 0, 0}, fmt::format("the folder {} does not exist; create it first", folder));
    else if (why == ENOTDIR)
      d.note(Location{given, 0, 0},
             fmt::format("a part of {} is a file, not a folder; choose another path", folder));
    throw UserError(std::move(d));
  }
  staged_.push_back({given, path, std::move(key), tmp, {}, fd});
}

void OutputFiles::flush() {
  WEAVE_ASSERT(!committed_, "OutputFiles::flush after commit");
  // Every open temporary fsynced at once, on up to kFlushThreads threads: the journal then commits
  // them together instead of one after another (one compile's 8 outputs: 1.4x faster at load 14,
  // bench/notes.md). Each file's own fsync still comes before any rename.
  std::vector<std::size_t> open;
  for (std::size_t k = 0; k < staged_.size(); ++k)
    if (staged_[k].fd >= 0) open.push_back(k);
  std::vector<int> errors(open.size(), 0);
  share_out(open.size(), kFlushThreads, [&](std::size_t i) {
    Staged& s = staged_[open[i]];
    const int fd = s.fd;
    s.fd = -1;
    if (!sync_and_close(fd)) errors[i] = errno;
  });
  for (std::size_t i = 0; i < open.size(); ++i) {
    if (errors[i] == 0) continue;
    const std::string given = staged_[open[i]].given;
    rollback();
    fail(given, errors[i]);
  }
}

void OutputFiles::commit() {
  WEAVE_ASSERT(!committed_, "OutputFiles::commit twice");
  // Every temporary on disk before any is renamed: a failed flush leaves all targets as they were.
  flush();
  committed_ = true;
  // Then the renames, and each folder flushed once, after its last rename. A file that a rename
  // replaces is held (an O_PATH descriptor) across it, so the rename only swaps the names: the
  // replaced file's blocks are freed when its hold is let go, all of them at once on several
  // threads beside the folders' flush, not one after another inside the renames (a free waits
  // milliseconds on a disk mounted with `discard`: most of a recompile's commit, bench/notes.md).
  std::vector<std::string> folders;
  std::vector<int> replaced;
  auto sync_folders = [&folders] {
    for (const std::string& f : folders) sync_folder(f);
  };
  for (std::size_t k = 0; k < staged_.size(); ++k) {
    Staged& s = staged_[k];
    try {
      if (s.tmp.empty()) {
        write_in_place(s.target, s.bytes);
      } else {
        const int old = ::open(s.target.c_str(), O_PATH | O_NOFOLLOW | O_CLOEXEC);
        if (old >= 0) replaced.push_back(old);
        if (::rename(s.tmp.c_str(), s.target.c_str()) != 0) fail(s.given, errno);
        const std::string folder = folder_of(s.target);
        if (std::find(folders.begin(), folders.end(), folder) == folders.end()) folders.push_back(folder);
      }
      s.tmp.clear();
    } catch (...) {
      sync_folders();
      for (const int fd : replaced) ::close(fd);
      for (std::size_t r = k; r < staged_.size(); ++r)
        if (!staged_[r].tmp.empty()) ::unlink(staged_[r].tmp.c_str());
      staged_.clear();
      throw;
    }
  }
  share_out(replaced.size(), kFlushThreads, [&](std::size_t i) { ::close(replaced[i]); }, sync_folders);
  staged_.clear();
  created_folders_.clear();
}

void OutputFiles::rollback() {
  for (const Staged& s : staged_) {
    if (s.fd >= 0) ::close(s.fd);
    if (!s.tmp.empty()) ::unlink(s.tmp.c_str());
  }
  staged_.clear();
  // rmdir removes only empty folders: nothing the user put there meanwhile is lost.
  for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) ::rmdir(it->c_str());
  created_folders_.clear();
}

OutputFiles::~OutputFiles() {
  if (!committed_) rollback();
}

OutputStream::OutputStream(const std::string& given, Mode mode) : given_(given) {
  check_output_path(given, false, mode == Mode::append);
  target_ = resolve_links(given);
  struct stat st {};
  const bool device = ::stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  int fd = -1;
  if (device) {
    fd = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
  } else if (mode == Mode::append) {
    // The resolved target itself, grown in place; O_NOFOLLOW: a link planted since is not followed.
    fd = ::open(target_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    appending_ = true;
  } else {
    tmp_ = target_ + ".tmp";
    // O_NOFOLLOW: a link planted at the temporary's name is not written through.
    fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
  }
  if (fd < 0) {
    const int err = errno;
    tmp_.clear();
    fail(given_, err);
  }
  f_ = ::fdopen(fd, "w");
  if (!f_) {
    const int err = errno;
    ::close(fd);
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
    tmp_.clear();
    fail(given_, err);
  }
}

void OutputStream::flush() {
  WEAVE_ASSERT(f_, "OutputStream::flush after commit");
  if (std::fflush(f_) != 0) fail(given_, errno);
}

void OutputStream::commit() {
  WEAVE_ASSERT(f_, "OutputStream::commit twice");
  std::FILE* f = f_;
  f_ = nullptr;
  int err = std::fflush(f) == 0 ? 0 : errno;
  if (!err && (!tmp_.empty() || appending_) && ::fsync(::fileno(f)) != 0) err = errno;
  if (std::fclose(f) != 0 && !err) err = errno;
  if (!err && !tmp_.empty() && ::rename(tmp_.c_str(), target_.c_str()) != 0) err = errno;
  if (err) {
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
    tmp_.clear();
    fail(given_, err);
  }
  if (!tmp_.empty()) sync_folder(target_);
  tmp_.clear();
}

OutputStream::~OutputStream() {
  if (!f_) return;
  std::fclose(f_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

}  // namespace weave::diag
