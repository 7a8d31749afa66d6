// The MCU emulator: the firmware (under qemu-system-arm, or native) behind a Unix socket, with fault injection on the wire.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace weave::firmware {

/// Faults injected per frame, independently in each direction.
struct FaultSpec {
  double drop = 0;     ///< probability that a frame is lost
  double corrupt = 0;  ///< probability that one bit of a frame is flipped
  double dup = 0;      ///< probability that a frame is delivered twice
  int delay_ms = 0;    ///< latency added to every frame
  std::uint32_t seed = 1;
  bool any() const { return drop > 0 || corrupt > 0 || dup > 0 || delay_ms > 0; }
};

/// Parses "drop=P,corrupt=P,dup=P,delay=MS,seed=N" (any subset, P in [0, 1)). Throws
/// std::invalid_argument with a message naming the bad item.
FaultSpec parse_faults(const std::string& text);

struct EmulatorOptions {
  std::string socket;      ///< where the host connects (unix socket path)
  bool native = false;     ///< run the native build of the firmware instead of QEMU
  double speed = 0;        ///< motions take their machine time / speed (0: instantly)
  FaultSpec faults;
  std::string image;       ///< the qemu board's firmware image (ELF)
  std::string qemu = "qemu-system-arm";
};

/// The qemu board's image: weave-fw-qemu.elf in $WEAVE_FIRMWARE, else in the installed
/// <bin>/../share/weave/firmware, else where this build put it (diag::data_dir); "" when none is
/// found and this build made none (the ARM toolchain was absent).
std::string default_qemu_image();

/// Requests from a signal handler: stop the emulator, or reset the MCU.
struct EmulatorSignals {
  std::atomic<bool> stop{false};
  std::atomic<bool> reset{false};
};

/// Runs the emulator in the foreground until `signals.stop`: starts the firmware, listens on
/// options.socket (one host at a time; the MCU keeps its state between hosts), relays frames
/// with the injected faults, and prints where it listens to `log`. Returns an exit code;
/// throws std::runtime_error for a setup failure (socket in use, QEMU missing, no image).
int run_emulator(const EmulatorOptions& options, EmulatorSignals& signals, std::FILE* log);

}  // namespace weave::firmware
