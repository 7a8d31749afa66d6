// Durable files: atomic replacement (readers see the old file or the whole new one), all-or-nothing output sets, locks.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "weave/diag/read_input.hpp"

namespace weave::diag {

/// Writes `bytes` to `path` via a temporary file in the same directory, flushed to disk,
/// renamed over `path`, and the directory flushed too (so a crash leaves either the old or
/// the new content: the simulator's --state and the run journal rely on this). A new file gets 0666 & ~umask permissions, a replaced
/// one keeps its own.
/// On any failure the temporary is removed, `path` is left as it was, and
/// UserError("PATH: error: cannot write file: reason") is thrown.
/// A symlink is followed (its target is replaced in the target's own folder, the link kept;
/// a dangling link's target is created when its folder exists: no folder is ever created
/// where a link points, by OutputFiles or check_output_path either). An existing path that is not a regular file
/// (/dev/null, /dev/full, /dev/stdout, a FIFO) cannot be replaced by a rename and is opened
/// and written in place instead, and a write error there is an error like any other; a
/// directory is refused. Errors name `path` as given, never the temporary.
/// The one atomic writer of weave: compile outputs, W-code, state files, journals, reports.
void write_file_atomic(const std::string& path, std::string_view bytes);

/// The outputs of one run, written all or nothing. stage() writes each file to a temporary
/// beside its target and starts its write to disk (creating missing folders when `create_folders`);
/// commit() waits until every temporary is on disk (the flushes overlap, fsynced on up to 8 threads
/// at once), then renames them
/// all into place and flushes each folder once. When a stage() fails (UserError as above, or
/// "cannot create the folder DIR: reason"), or the set is destroyed without commit(), every
/// temporary and every folder the set created is removed again: a failed run leaves the disk
/// as it was. Naming one file twice is refused. Devices (/dev/null) are written at commit().
class OutputFiles {
public:
  explicit OutputFiles(bool create_folders) : create_folders_(create_folders) {}
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  void stage(const std::string& path, std::string_view bytes);
  /// Waits until every temporary staged so far is on disk. A failed flush (a disk error)
  /// removes every temporary and throws UserError. commit() flushes first.
  void flush();
  /// flush(), then renames every staged file into place (nothing is renamed when the flush
  /// fails) and flushes each folder once. A rename can
  /// only fail when the disk changes under us (e.g. a folder removed); the remaining
  /// temporaries are then removed and UserError thrown.
  void commit();

private:
  struct Staged {
    std::string given;   // as the user wrote it, for messages
    std::string target;  // where it goes (a symlink resolved)
    std::string key;     // target made canonical: one file named twice is refused
    std::string tmp;     // empty: written in place at commit (a device)
    std::string bytes;   // for in-place writes only
    int fd = -1;         // the temporary, open until commit() has flushed it
  };
  // At most this many temporaries wait open for their flush; later ones are flushed at once.
  static constexpr std::size_t kMaxUnsynced = 64;
  // flush() fsyncs the open temporaries on at most this many threads at once.
  static constexpr std::size_t kFlushThreads = 8;
  void rollback();
  bool create_folders_;
  bool committed_ = false;
  std::vector<Staged> staged_;
  std::vector<std::string> created_folders_;  // in creation order (outermost first)
};

/// One output written while a job runs (the GPIO virtual chip's trace), with the rules of
/// write_file_atomic: opened only after check_output_path(path) (a folder, a missing folder
/// or an unwritable one refused before the job); a device or FIFO (/dev/null, /dev/full) is
/// opened and written in place, never replaced; else the text goes to TARGET.tmp beside the
/// file the path resolves to (a symlink followed, the link kept) and commit() flushes it to
/// disk and renames it over TARGET. One writer per target (the caller holds the job's
/// lock); a TARGET.tmp left by a killed run is overwritten. Destroyed without commit(): the
/// temporary is removed and TARGET left as it was. Errors are UserError("PATH: error:
/// cannot write file: reason") naming `path` as given.
/// Mode::append (the run's --log): the file the path resolves to is grown in place (created
/// when missing, in a folder that must exist; an existing one must itself be writable), so
/// what was written before commit() stays; commit() flushes it to disk.
class OutputStream {
public:
  enum class Mode { replace, append };
  explicit OutputStream(const std::string& path, Mode mode = Mode::replace);
  ~OutputStream();
  OutputStream(const OutputStream&) = delete;
  OutputStream& operator=(const OutputStream&) = delete;

  /// The stream to print to (buffered); null after commit().
  std::FILE* file() const { return f_; }
  /// Writes out what is buffered; throws UserError when the device or disk refuses it
  /// (a write to /dev/full fails here, at the first flush, before any motion).
  void flush();
  /// flush(), then the temporary to disk and renamed into place (a device: nothing more).
  /// Throws UserError; the temporary is then removed.
  void commit();
  /// "PATH.tmp" while a temporary is open, else "".
  const std::string& temporary() const { return tmp_; }

private:
  std::string given_;
  std::string target_;
  std::string tmp_;
  std::FILE* f_ = nullptr;
  bool appending_ = false;
};

/// The path a write to `path` lands on: every symlink followed, dangling ones too (a
/// relative link is relative to its own folder). `path` itself when it is no link.
std::string resolve_links(const std::string& path);

/// Judges an output path before any work is done, so that a long job does not fail at its
/// end: throws UserError("PATH: error: cannot write file: why") when `path` is a folder, when
/// its folder is missing (unless `create_folders`: then the first folder up that exists must
/// be a writable folder), is a file, or is not writable, or when a device is not writable.
/// `append`: the file is appended to in place (a log, a journal on --resume), so an
/// existing one must itself be writable rather than its folder.
void check_output_path(const std::string& path, bool create_folders = false, bool append = false);

/// Test hook: when set, called with each output path as given before its temporary is
/// written; a non-zero errno fails that write (e.g. ENOSPC for a full disk).
namespace testing {
extern std::function<int(const std::string&)> write_fault;
}

/// read_input_if_exists(path, kind, text): the whole file into `text`, false when `path`
/// does not exist; throws UserError when it exists but cannot be read (a folder, a device,
/// larger than the kind's limit, the system's reason).
bool read_file_if_exists(const std::string& path, std::string& text, InputKind kind = InputKind::journal);

/// An exclusive advisory lock (flock) on `path`, held for the object's lifetime (and
/// released by the kernel when the process dies). The lock is taken on the companion file
/// `path.lock` beside the file `path` resolves to (symlinks followed), because `path` itself
/// may be replaced by rename (state files) and because the lock file records the holder's
/// pid. The holder removes the lock file when it lets go (every return, error or signal
/// that unwinds); a taker checks that the file it locked is still the one on disk, so a
/// removal racing with it is harmless. Only a killed process (SIGKILL) leaves one behind,
/// and the next run takes it over. A path that is a device (/dev/null) is not locked.
/// Throws UserError "<what> <path> is in use by another weave process (pid N)" when held.
class FileLock {
public:
  FileLock(const std::string& path, const std::string& what);
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

private:
  int fd_ = -1;
  std::string lock_path_;
};

}  // namespace weave::diag
