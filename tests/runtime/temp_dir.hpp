// Test helper: a fresh scratch directory per test, on tmpfs when there is one (fsync-heavy tests stay fast).
#pragma once

#include <filesystem>
#include <string>
#include <unistd.h>

namespace weave::test {

class TempDir {
public:
  explicit TempDir(const std::string& name) {
    static int counter = 0;
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    path_ = base / ("weave-test-" + std::to_string(::getpid()) + "-" + std::to_string(++counter) + "-" + name);
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

}  // namespace weave::test
