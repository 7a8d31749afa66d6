// Board `native`: the firmware core as a host process (or thread), its link a byte-stream file descriptor, its actuators emulated.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "weave/firmware/core.hpp"

namespace weave::firmware {

class NativeMcu {
public:
  explicit NativeMcu(uint16_t warps = 100);
  ~NativeMcu();
  /// Runs the firmware on the connected stream `fd` until the other side closes it or
  /// `stop` becomes true; the machine state survives into the next serve(). Honours reset().
  void serve(int fd, const std::atomic<bool>& stop);
  /// Asks for an MCU reset (power-on state, new boot nonce) at the next loop turn;
  /// callable from another thread. resets_done() counts the resets that have happened.
  void reset() { reset_requested_.store(true); }
  unsigned resets_done() const { return resets_done_.load(); }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> reset_requested_{false};
  std::atomic<unsigned> resets_done_{0};
};

}  // namespace weave::firmware
