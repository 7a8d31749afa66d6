// inotify on the folders of the watched files: events filtered by name, bursts coalesced.
#include "weave/watch/folder_watch.hpp"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::watch {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kMask = IN_CLOSE_WRITE | IN_MODIFY | IN_CREATE | IN_MOVED_TO | IN_MOVED_FROM | IN_DELETE |
                                IN_ATTRIB | IN_DELETE_SELF | IN_MOVE_SELF;

}  // namespace

std::string watch_name(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = path;
  return p.lexically_normal().string();
}

FolderWatch::FolderWatch() : fd_(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {
  if (fd_ < 0)
    throw diag::UserError(fmt::format("cannot watch the recipe's files (inotify): {}{}", std::strerror(errno),
                                      errno == EMFILE ? "; raise fs.inotify.max_user_instances or stop another watcher"
                                                      : ""));
}

FolderWatch::~FolderWatch() {
  if (fd_ >= 0) ::close(fd_);
}

void FolderWatch::set_files(const std::vector<std::string>& files) {
  files_.clear();
  std::set<std::string> wanted;
  for (const auto& f : files) {
    const std::string name = watch_name(f);
    files_.insert(name);
    wanted.insert(fs::path(name).parent_path().string());
  }
  for (auto it = folders_.begin(); it != folders_.end();) {
    if (wanted.erase(it->second) == 0) {
      ::inotify_rm_watch(fd_, it->first);
      it = folders_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& folder : wanted) {
    const int wd = ::inotify_add_watch(fd_, folder.c_str(), kMask);
    if (wd >= 0) folders_[wd] = folder;
  }
}

// Drains what the kernel has queued; true when any event was read.
bool FolderWatch::read_events(std::set<std::string>& changed) {
  alignas(inotify_event) char buf[64 * 1024];
  bool any = false;
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) return any;  // EAGAIN: drained
    any = true;
    for (ssize_t at = 0; at < n;) {
      const auto* ev = reinterpret_cast<const inotify_event*>(buf + at);
      at += static_cast<ssize_t>(sizeof(inotify_event) + ev->len);
      const auto folder = folders_.find(ev->wd);
      if (folder == folders_.end()) continue;
      if (ev->mask & (IN_DELETE_SELF | IN_MOVE_SELF | IN_IGNORED)) {
        // The folder itself went away: every file in it changed, and the next set_files()
        // watches it again if it is back by then.
        for (const auto& f : files_)
          if (fs::path(f).parent_path() == folder->second) changed.insert(f);
        if (ev->mask & IN_IGNORED) folders_.erase(folder);
        continue;
      }
      if (ev->len == 0) continue;
      const std::string name = (fs::path(folder->second) / ev->name).string();
      if (files_.count(name)) changed.insert(name);
    }
  }
}

std::vector<std::string> FolderWatch::wait(int stop_fd, int quiet_ms, int max_ms) {
  using clock = std::chrono::steady_clock;
  std::set<std::string> changed;
  clock::time_point first{};
  for (;;) {
    pollfd p[2] = {{fd_, POLLIN, 0}, {stop_fd, POLLIN, 0}};
    int timeout = -1;
    if (!changed.empty()) {
      const auto left = max_ms - std::chrono::duration_cast<std::chrono::milliseconds>(clock::now() - first).count();
      timeout = static_cast<int>(std::max<long long>(0, std::min<long long>(quiet_ms, left)));
    }
    const int r = ::poll(p, stop_fd >= 0 ? 2 : 1, timeout);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw diag::InternalError(fmt::format("weave watch: poll: {}", std::strerror(errno)));
    if (stop_fd >= 0 && (p[1].revents & POLLIN)) return {};
    if (r == 0) break;  // quiet for quiet_ms (or max_ms reached): the burst is over
    const bool had = !changed.empty();
    read_events(changed);
    if (!had && !changed.empty()) first = clock::now();
  }
  return {changed.begin(), changed.end()};
}

}  // namespace weave::watch
