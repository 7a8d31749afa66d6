// Waiting for a save of any of a set of files with inotify, watching their folders so that saves by rename are seen.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace weave::watch {

/// Watches the folders of a set of files. A file counts as changed when it is written and
/// closed, created, moved or renamed onto (how editors that write a new file and rename it
/// over the old one save), deleted, or its attributes change. Events on other files of the
/// same folders (the outputs, an editor's swap files) are ignored.
class FolderWatch {
public:
  /// Throws UserError when inotify cannot be set up (the system's reason, e.g. the limit on
  /// instances).
  FolderWatch();
  ~FolderWatch();
  FolderWatch(const FolderWatch&) = delete;
  FolderWatch& operator=(const FolderWatch&) = delete;

  /// Watches exactly `files` from now on (folders no longer needed are dropped). A folder
  /// that cannot be watched (missing, removed) is skipped: its files are seen again only once
  /// a later set_files() (after a round started by another save) finds it.
  void set_files(const std::vector<std::string>& files);

  /// Blocks until a watched file changes, then goes on reading events until none has come
  /// for `quiet_ms` (so that a burst of saves is one change; at most `max_ms` in all), and
  /// returns the changed files, sorted. Returns an empty list, at once, when `stop_fd`
  /// (e.g. a signalfd, or -1 for none) becomes readable.
  std::vector<std::string> wait(int stop_fd, int quiet_ms = 100, int max_ms = 2000);

private:
  bool read_events(std::set<std::string>& changed);
  int fd_ = -1;
  std::map<int, std::string> folders_;   // watch descriptor -> folder
  std::set<std::string> files_;          // folder + "/" + name, as lexically normal absolute paths
};

/// `path` made absolute and lexically normal (no symlink resolved): how FolderWatch names files.
std::string watch_name(const std::string& path);

}  // namespace weave::watch
