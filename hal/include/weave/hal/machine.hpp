// A machine backend: the capabilities together, with fault latching, homing, parking and the committed motion tag.
#pragma once

#include <string>

#include "weave/hal/clamp.hpp"
#include "weave/hal/jacquard.hpp"
#include "weave/hal/limiters.hpp"
#include "weave/hal/profile.hpp"
#include "weave/hal/reed.hpp"
#include "weave/hal/sensors.hpp"
#include "weave/hal/shuttle.hpp"
#include "weave/hal/state.hpp"
#include "weave/hal/warp_beams.hpp"

namespace weave::hal {

/// Every backend (simulator, MCU link, GPIO rig) implements this. Calls come from one
/// runtime thread, except estop() which may come from any thread or a signal-safe
/// context. Every motion method blocks until the motion is complete and throws Fault on
/// refusal or failure; once faulted the backend refuses every motion until reset().
class Machine {
public:
  virtual ~Machine() = default;

  virtual std::string backend_name() const = 0;
  virtual const Profile& profile() const = 0;

  virtual Jacquard& jacquard() = 0;
  virtual WarpBeams& beams() = 0;
  virtual Reed& reed() = 0;
  virtual Limiters& limiters() = 0;
  virtual Clamp& clamp() = 0;
  virtual Shuttle& shuttle() = 0;
  virtual const Sensors& sensors() const = 0;

  /// Clears a latched fault. Blocks briefly (~1 s: drivers re-enabled). The machine is
  /// no longer homed afterwards. Throws Fault if the cause persists.
  virtual void reset() = 0;
  /// Homes every axis (platform up, solenoids off, reed near the heddles, blade released,
  /// limiters open, clamp pressing) and puts the shuttle on `shuttle_side`; zeroes the
  /// job counters (paid-out lengths, weft, clock). Blocks (~30 s). Refused while faulted.
  virtual void home(Side shuttle_side) = 0;
  /// Safe rest for a stop or the end of a job: reed back, blade released, limiters open,
  /// clamp pressing, platform down with every solenoid off. Blocks (~10 s). Refused while
  /// faulted or not homed.
  virtual void park() = 0;
  /// Emergency stop: halts every axis at once and latches a fault ("emergency stop").
  /// Never blocks, never throws; safe to call from a signal handler or another thread.
  virtual void estop() noexcept = 0;

  virtual bool faulted() const = 0;
  /// What the machine reports about itself (from its sensors and controller).
  virtual MachineState state() const = 0;
  /// The tag of the motion the runtime is about to perform. A backend whose motions outlive
  /// the host (the MCU) records it machine-side together with the motion's effect, so that
  /// no crash window lies between the two; others ignore it (commit() records the tag).
  virtual void tag_next(const MotionTag& tag) { (void)tag; }
  /// Records that the motion `tag` has completed; the machine keeps the last tag with its
  /// state so that after a host crash the host can ask how far a command got. Blocks until
  /// durable (simulator: the --state file is replaced atomically and fsync'ed).
  virtual void commit(const MotionTag& tag) = 0;
  /// Identifies the controller's power-on session (the MCU's boot nonce, in hex): it changes
  /// when the controller is reset and so loses the machine's position and counts. Empty when
  /// the backend has no such controller (the simulator keeps its state in its --state file).
  virtual std::string boot_id() const { return {}; }
  /// Whether the controller was reset during this session (the MCU's boot nonce changed, or
  /// it reported itself unconfigured): the fault that follows cannot be resumed plainly.
  virtual bool was_reset() const { return false; }
  /// After a controller reset, once homed again: takes over the host's record of the job's
  /// accounting (`paid_out_mm`, `weft_mm`, `travels`, `beatups`, `clock_s`, `motions`,
  /// `last`; the pose is left alone), so the job continues with its counts. Not a motion;
  /// blocks until the machine has it. Throws diag::UserError where the backend cannot.
  virtual void adopt_counts(const MachineState& counts);
  /// Whether restore() can set this machine's whole state (a model can; real hardware cannot).
  virtual bool can_restore() const { return false; }
  /// Replaces the whole physical state (the REPL's `goto`); not a motion. Only when
  /// can_restore(); otherwise throws diag::UserError naming the backend.
  virtual void restore(const MachineState& s);
};

}  // namespace weave::hal
