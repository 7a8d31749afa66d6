// Test helper: `weave mcu-emulator --native` on a thread of the test, with an MCU reset that waits until the rebooted firmware answers.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "weave/firmware/emulator.hpp"

namespace weave::test {

/// The emulator with the native firmware on a thread, for one test.
class NativeEmulator {
public:
  explicit NativeEmulator(const std::string& socket, const std::string& faults = "", double speed = 0) {
    options_.socket = socket;
    options_.native = true;
    options_.speed = speed;
    if (!faults.empty()) options_.faults = firmware::parse_faults(faults);
    log_ = std::tmpfile();
    thread_ = std::thread([this] { firmware::run_emulator(options_, signals_, log_); });
    for (int i = 0; i < 6000; ++i) {  // up to 60 s for "listening"
      if (log().find("listening") != std::string::npos) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    FAIL("the native emulator did not start");
  }
  NativeEmulator(const NativeEmulator&) = delete;
  NativeEmulator& operator=(const NativeEmulator&) = delete;
  ~NativeEmulator() {
    signals_.stop.store(true);
    thread_.join();
    std::fclose(log_);
  }
  /// Asks for a reset and returns at once (the emulator acts on it within a few ms).
  void reset_mcu() { signals_.reset.store(true); }
  /// Resets the MCU and returns once the rebooted firmware has answered the emulator, so that
  /// every later frame reaches the new firmware. Fails the test after 10 s.
  void reset_mcu_and_wait() {
    const std::size_t before = count(log(), "answers again");
    signals_.reset.store(true);
    for (int i = 0; i < 1000; ++i) {
      if (count(log(), "answers again") > before) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    FAIL("the native MCU did not answer within 10 s of its reset: " << log());
  }
  std::string device() const { return "unix:" + options_.socket; }
  /// What the emulator printed so far.
  /// Read with pread, so that the emulator thread's writes keep their place in the file.
  std::string log() {
    std::fflush(log_);
    std::string s;
    char buf[4096];
    for (off_t at = 0;;) {
      const ssize_t n = ::pread(::fileno(log_), buf, sizeof buf, at);
      if (n <= 0) break;
      s.append(buf, static_cast<std::size_t>(n));
      at += n;
    }
    return s;
  }

private:
  static std::size_t count(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
  }
  firmware::EmulatorOptions options_;
  firmware::EmulatorSignals signals_;
  std::FILE* log_ = nullptr;
  std::thread thread_;
};

}  // namespace weave::test
