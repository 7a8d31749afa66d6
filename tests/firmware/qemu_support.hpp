// Test helper for the end-to-end runs under QEMU: whether QEMU and the image are there, `weave mcu-emulator` as a child process, and a paced machine profile.
#pragma once

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/core.h>

#include "command_line.hpp"
#include "data_path.hpp"
#include "process.hpp"
#include "temp_dir.hpp"
#include "weave/diag/atomic_file.hpp"

namespace weave::test {

inline bool have_qemu() {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "";
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty() && ::access((dir + "/qemu-system-arm").c_str(), X_OK) == 0) return true;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}

/// Fails the test case where qemu-system-arm is absent or the image was not built.
inline void require_qemu() {
  if (!have_qemu()) FAIL("qemu-system-arm is not installed: run scripts/bootstrap (the end-to-end tests under QEMU need it)");
#ifndef WEAVE_QEMU_IMAGE
  FAIL("qemu-system-arm is installed but the qemu board's image was not built (arm-none-eabi-gcc missing: run "
       "scripts/bootstrap and reconfigure)");
#endif
}

inline std::string read_text(const std::string& path) {
  std::string s;
  diag::read_file_if_exists(path, s);
  return s;
}

/// `weave mcu-emulator` under QEMU as a child process, stopped with SIGTERM.
class QemuEmulator {
public:
  QemuEmulator(const TempDir& dir, std::vector<std::string> extra = {}) : log_(dir.file("emulator.err")) {
    socket_ = dir.file("mcu.sock");
    std::vector<std::string> args{weave_exe(), "mcu-emulator", "--socket", socket_};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = spawn(args, dir.file("emulator.out"), log_);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (log().find("listening on") == std::string::npos) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        FAIL("mcu-emulator exited: " << log());
      }
      if (std::chrono::steady_clock::now() > until) FAIL("mcu-emulator did not listen within 60 s: " << log());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  QemuEmulator(const QemuEmulator&) = delete;
  QemuEmulator& operator=(const QemuEmulator&) = delete;
  ~QemuEmulator() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      wait_exit(pid_);
    }
  }
  std::string device() const { return "unix:" + socket_; }
  void reset_mcu() const { ::kill(pid_, SIGUSR1); }
  /// SIGKILL: no handler, no destructor runs.
  void kill_hard() {
    ::kill(pid_, SIGKILL);
    wait_exit(pid_);
    pid_ = -1;
  }
  pid_t pid() const { return pid_; }
  std::string log() const { return read_text(log_); }

private:
  std::string log_;
  std::string socket_;
  pid_t pid_ = -1;
};

/// A profile whose every motion takes `s` seconds (so that a paced run is always moving).
inline std::string even_profile(const TempDir& dir, double s) {
  const std::string p = dir.file("profile.json");
  std::string t;
  for (const char* k : {"reset", "home", "park", "platform", "solenoids", "beam_per_mm", "reed_to_middle",
                        "reed_under_clamp", "reed_back", "blade", "limiters", "clamp", "shuttle_travel"})
    t += fmt::format("{}\"{}\": {}", t.empty() ? "" : ", ", k, k == std::string("beam_per_mm") ? s / 2 : s);
  diag::write_file_atomic(p, "{\"timings_s\": {" + t + "}}\n");
  return p;
}

}  // namespace weave::test
