// The standard library read once per process: SourceFile::load() behind a cache checked against the file's stat.
#include "weave/diag/source_cache.hpp"

#include <map>
#include <mutex>

#include <sys/stat.h>

namespace weave::diag {

SourcePtr load_source_cached(const std::string& path, InputKind kind) {
  struct Stamp {
    dev_t dev;
    ino_t ino;
    off_t size;
    long long mtime_ns;
    bool operator==(const Stamp&) const = default;
  };
  struct Entry {
    Stamp stamp;
    InputKind kind;
    SourcePtr src;
  };
  auto stamp_of = [](const std::string& p, Stamp& out) {
    struct stat st{};
    if (p.find('\0') != std::string::npos || ::stat(p.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
    out = Stamp{st.st_dev, st.st_ino, st.st_size, st.st_mtim.tv_sec * 1'000'000'000LL + st.st_mtim.tv_nsec};
    return true;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  Stamp before{};
  if (path == "-" || !stamp_of(path, before)) return SourceFile::load(path, kind);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(path); it != cache.end() && it->second.stamp == before && it->second.kind == kind)
      return it->second.src;
  }
  SourcePtr src = SourceFile::load(path, kind);
  // Kept only when the file did not change while it was read.
  Stamp after{};
  if (stamp_of(path, after) && after == before) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (cache.size() >= 64) cache.clear();
    cache[path] = Entry{before, kind, src};
  }
  return src;
}

}  // namespace weave::diag
