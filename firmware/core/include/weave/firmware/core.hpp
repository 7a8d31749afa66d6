// The portable firmware core: protocol endpoint, exactly-once command queue, motion executor, machine state, interlocks and watchdog; freestanding, run by every board.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "weave/hal/interlocks.hpp"
#include "weave/protocol/protocol.hpp"

namespace weave::firmware {

inline constexpr uint8_t kFirmwareMajor = 1, kFirmwareMinor = 1, kFirmwarePatch = 0;

struct BoardInfo {
  protocol::Board board = protocol::Board::native;
  uint16_t warps = 100;
  uint32_t steps_per_mm = 1000;
  bool emulated = true;  ///< actuators emulated in the firmware: accepts emu_config (speed)
};

/// What a board gives the core. Calls come from the core's single thread of control.
class Board {
public:
  /// Queues bytes for the host link (never blocks for long; drops nothing).
  virtual void send(const uint8_t* data, size_t n) = 0;
  /// Starts driving the actuators for `m` (already checked by the interlocks); the motion
  /// should take `duration_us` (emulated boards: already scaled by the speed factor), from `now_us`.
  virtual void start(const protocol::MotionCmd& m, uint64_t duration_us, uint64_t now_us) = 0;
  /// Whether the motion started last has finished (the sensors confirm it), at `now_us`.
  virtual bool finished(uint64_t now_us) = 0;
  /// Halts every axis at once and de-energises what can be (e-stop, watchdog, fault).
  virtual void stop_all() = 0;

protected:
  ~Board() = default;
};

/// Actuators emulated in the firmware (boards native and qemu): a motion finishes, and the
/// position sensors answer, once its time has passed.
class EmulatedActuators {
public:
  void start(uint64_t duration_us, uint64_t now_us) { until_us_ = now_us + duration_us; }
  bool finished(uint64_t now_us) const { return now_us >= until_us_; }
  void stop_all() { until_us_ = 0; }

private:
  uint64_t until_us_ = 0;
};

class Core {
public:
  Core(Board& board, const BoardInfo& info, uint32_t boot_nonce);

  /// One byte from the host link at time `now_us` (microseconds since boot).
  void receive(uint8_t byte, uint64_t now_us);
  /// Advances the executing motion and the watchdog; call often (every ms at least).
  void poll(uint64_t now_us);
  /// Emergency stop from the machine side (a button): as the estop frame.
  void estop();

  const protocol::Status& status() const { return st_; }
  int32_t counter(int beam) const { return paid_[beam]; }
  bool busy() const { return busy_; }

private:
  void handle(const protocol::Frame& f, uint64_t now_us);
  void sequenced(const protocol::Frame& f, uint64_t now_us, protocol::Frame& reply);
  void motion(const protocol::Frame& f, uint64_t now_us, protocol::Frame& reply);
  void complete(uint64_t now_us);
  void latch(protocol::FaultKind kind, uint8_t refusal, uint8_t motion, int16_t warp);
  void nak(protocol::Frame& reply, protocol::Nak why, uint8_t refusal = 0, int16_t warp = -1);
  void status_reply(protocol::Frame& reply);
  void send(const protocol::Frame& f);
  uint64_t duration_us(const protocol::MotionCmd& m) const;

  Board& board_;
  BoardInfo info_;
  protocol::Parser parser_;
  protocol::Status st_;
  protocol::Config config_;
  uint32_t speed_milli_ = 0;  ///< emulated boards: motion time / (speed_milli / 1000); 0 = instantly
  int32_t paid_[protocol::kMaxWarps] = {};
  // Exactly once: the last sequenced frame's number and its reply, re-sent for a duplicate.
  bool has_last_ = false;
  uint16_t last_seq_ = 0;
  uint8_t last_reply_[protocol::kMaxFrame] = {};
  size_t last_reply_n_ = 0;
  // The executing motion.
  bool busy_ = false;
  protocol::MotionCmd current_;
  uint64_t current_us_ = 0;
  uint64_t last_rx_us_ = 0;
};

}  // namespace weave::firmware
