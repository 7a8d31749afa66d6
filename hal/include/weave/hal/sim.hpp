// The simulator backend: a complete state model of the machine with interlocks, timing, thread accounting and a state file.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "weave/hal/machine.hpp"
#include "weave/hal/motion.hpp"

namespace weave::hal {

/// A full backend, not a mock: every motion is checked against the same interlocks as
/// the host (refusal() in motion.hpp), refused motions latch a fault, each motion takes
/// its profile time on a machine clock (and, with speed > 0, duration/speed of real
/// time), and thread paid out is accounted per beam and for the weft. With a state
/// path, the physical state (including the last committed tag) is loaded at start and
/// replaced atomically on every commit(), home, reset and fault, so it survives the host.
/// A home or reset is saved together with the tag given to tag_next() before it, so that
/// no kill of the host can leave its effect recorded without its tag.
class SimMachine final : public Machine {
public:
  SimMachine(Profile profile, double speed = 0, std::string state_path = "");
  ~SimMachine() override;

  std::string backend_name() const override { return "sim"; }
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
  MachineState state() const override { return state_; }
  void tag_next(const MotionTag& tag) override;
  void commit(const MotionTag& tag) override;

  bool can_restore() const override { return true; }
  void restore(const MachineState& s) override;
  void set_speed(double speed) { speed_ = speed; }
  double speed() const { return speed_; }

  /// Runs one motion: machine-side interlock check (refusal latches a fault and throws),
  /// wait, state update. Public so that the capability views can share it.
  void run(const Motion& m);

private:
  void latch(const std::string& why);
  void persist() const;
  void save_with_pending_tag();
  struct Views;
  Profile profile_;
  double speed_;
  std::string state_path_;
  MachineState state_;
  std::optional<MotionTag> pending_;  ///< the tag of the motion under way (tag_next), until commit
  std::atomic<bool> estop_requested_{false};
  std::unique_ptr<Views> views_;
};

}  // namespace weave::hal
