// The MCU backend: hal::Machine over the framed serial link to the machine's firmware (docs/protocol.md).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "weave/hal/machine.hpp"
#include "weave/hal/motion.hpp"

namespace weave::hal {

/// A byte stream to the MCU: a Unix socket (`unix:PATH`, the emulator) or a serial device
/// (`/dev/ttyXXX`, raw termios at `baud`).
class McuLink {
public:
  /// Opens `device`. Throws diag::UserError naming the device and what to check.
  McuLink(const std::string& device, int baud);
  McuLink(const McuLink&) = delete;
  McuLink& operator=(const McuLink&) = delete;
  ~McuLink();
  /// Writes all of `data`; throws Fault when the link is gone.
  void write(const std::uint8_t* data, std::size_t n);
  /// Waits up to `timeout_ms` for bytes; returns how many were read (0 on timeout). Throws
  /// Fault when the link is closed by the other side.
  std::size_t read(std::uint8_t* buf, std::size_t cap, int timeout_ms);
  /// Signal-safe single write (the e-stop frame); errors are ignored.
  void write_now(const std::uint8_t* data, std::size_t n) noexcept;
  const std::string& device() const { return device_; }
  int fd() const { return fd_; }

private:
  std::string device_;
  int fd_ = -1;
};

/// Link statistics, for the bench and for diagnostics.
struct McuStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t retransmissions = 0;
  std::uint64_t bad_frames_received = 0;
  std::uint64_t naks = 0;
};

/// Every motion is checked machine-side by the firmware with the same interlocks
/// (interlocks.hpp); state() is the MCU's own report (status and beam counters, read back
/// over the link), so the run report's thread consumption comes from the MCU. Blocking:
/// each motion blocks until the MCU reports it finished, polling its status (which is also
/// the heartbeat its watchdog waits for). Faults: an MCU refusal, watchdog trip or e-stop,
/// an MCU reset (boot nonce changed) and a dead link all throw Fault and latch.
class McuMachine final : public Machine {
public:
  /// Connects, checks the handshake (protocol version, board, warp count >= profile.warps),
  /// sends the timing model and waits for a motion left running by an earlier host to end.
  McuMachine(Profile profile, const std::string& device, int baud = 115200, int watchdog_ms = 1000);
  ~McuMachine() override;

  std::string backend_name() const override { return "mcu"; }
  const Profile& profile() const override { return profile_; }
  Jacquard& jacquard() override;
  WarpBeams& beams() override;
  Reed& reed() override;
  Limiters& limiters() override;
  Clamp& clamp() override;
  Shuttle& shuttle() override;
  const Sensors& sensors() const override;

  void reset() override;
  void home(Side shuttle_side) override;
  void park() override;
  void estop() noexcept override;
  bool faulted() const override;
  /// The MCU's last report; older than 200 ms (e.g. an idle REPL), it is asked again first, so a
  /// fault latched machine-side (watchdog, e-stop button, reset) shows. Never throws.
  MachineState state() const override;
  void tag_next(const MotionTag& tag) override { next_tag_ = tag; }
  void commit(const MotionTag& tag) override;
  std::string boot_id() const override;
  bool was_reset() const override { return reset_seen_; }
  /// The `adopt` frames (docs/protocol.md); the counts must be whole MCU units.
  void adopt_counts(const MachineState& counts) override;

  /// Runs one motion on the MCU (used by the capability views).
  void run(const Motion& m);
  /// Asks the MCU for its status and counters now (REPL `status`, tests).
  void refresh();
  const McuStats& stats() const { return stats_; }
  /// "qemu board, firmware 1.0.0, protocol 1, 100 warps, 1000 steps/mm"
  std::string identity() const { return identity_; }

private:
  struct Views;
  struct Reply;
  void handshake();
  Reply transact(std::uint8_t type, const std::uint8_t* payload, std::size_t n, bool sequenced);
  void absorb_status(const void* status);
  void read_counters();
  void confirm_estop();
  [[noreturn]] void fail(const std::string& why);
  std::string fault_text() const;

  Profile profile_;
  std::unique_ptr<McuLink> link_;
  int watchdog_ms_;
  std::uint32_t nonce_ = 0;
  std::uint32_t steps_per_mm_ = 1;
  std::uint16_t next_seq_ = 0;
  double srtt_ms_ = 10;  ///< smoothed round trip
  std::uint32_t counters_gen_ = 0;
  bool counters_known_ = false;
  bool configured_ = false;  ///< this session configured the MCU (an unconfigured report = it was reset)
  std::string identity_;
  bool reset_seen_ = false;  ///< the MCU was reset under this host
  std::string host_fault_;  ///< a fault seen by the host (link, reset), latched until reset()
  MachineState state_;
  bool state_busy_ = false;
  std::chrono::steady_clock::time_point reported_at_{};  ///< the MCU reports a motion executing
  int fault_kind_ = 0, fault_refusal_ = 0, fault_motion_ = 0, fault_warp_ = -1;
  MotionTag next_tag_;
  Motion last_motion_;
  MachineState before_last_;
  std::atomic<bool> estop_requested_{false};
  std::uint8_t estop_frame_[16] = {};
  std::size_t estop_frame_n_ = 0;
  McuStats stats_;
  std::unique_ptr<Views> views_;
};

}  // namespace weave::hal
