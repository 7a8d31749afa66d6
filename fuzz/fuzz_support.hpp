// Helpers shared by the fuzz targets: inputs as text, and as a file for the readers that take a path.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace weave::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A scratch folder of this process (removed at exit), for readers that only take a path.
/// In memory (/dev/shm) when the machine has it: on a disk, rewriting a file for every input
/// made ext4 start a write-back at each close (its replace-by-truncate heuristic), and the
/// mesh target spent most of its time waiting for the disk. Else $TMPDIR or /tmp.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::error_code shm_ec;
    const bool shm = std::filesystem::is_directory("/dev/shm", shm_ec) && ::access("/dev/shm", W_OK) == 0;
    std::filesystem::path d = std::filesystem::path(shm ? "/dev/shm" : tmp && *tmp ? tmp : "/tmp") /
                              ("weave-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    static const std::filesystem::path keep = d;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return d;
  }();
  return dir;
}

/// Writes the input to scratch_dir()/name (replacing it) and returns the path.
inline std::string write_scratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = (scratch_dir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace weave::fuzz
