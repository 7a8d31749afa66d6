// The simulator backend: interlocks, machine clock, real-time pacing, thread accounting and the persisted state.
#include "weave/hal/sim.hpp"

#include <chrono>
#include <thread>

#include <fmt/core.h>

#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/hal/fault.hpp"
#include "weave/hal/motion_views.hpp"

namespace weave::hal {

// The capability interfaces are thin views that turn each call into a Motion for run().
struct SimMachine::Views : MotionViews<SimMachine> {
  StateSensors<SimMachine> sensors;
  explicit Views(SimMachine& s) : MotionViews<SimMachine>(s), sensors(s) {}
};

SimMachine::SimMachine(Profile profile, double speed, std::string state_path)
    : profile_(std::move(profile)), speed_(speed), state_path_(std::move(state_path)),
      state_(MachineState::power_up(profile_.warps)), views_(std::make_unique<Views>(*this)) {
  std::string text;
  if (!state_path_.empty() && diag::read_input_if_exists(state_path_, diag::InputKind::state, text)) {
    MachineState loaded = state_from_json(text, state_path_);
    if (loaded.warps != profile_.warps)
      throw diag::UserError(fmt::format("{}: the state file is of a machine with {} warps, the profile `{}` has {}",
                                        state_path_, loaded.warps, profile_.name, profile_.warps));
    state_ = std::move(loaded);
  }
}

SimMachine::~SimMachine() {
  // An emergency stop pressed from a signal handler is latched here at the latest, so that
  // the state file remembers it as a real controller would.
  if (estop_requested_.load() && !state_.faulted) {
    try {
      latch("emergency stop");
    } catch (...) {
    }
  }
}

Jacquard& SimMachine::jacquard() { return views_->jacquard; }
WarpBeams& SimMachine::beams() { return views_->beams; }
Reed& SimMachine::reed() { return views_->reed; }
Limiters& SimMachine::limiters() { return views_->limiters; }
Clamp& SimMachine::clamp() { return views_->clamp; }
Shuttle& SimMachine::shuttle() { return views_->shuttle; }
const Sensors& SimMachine::sensors() const { return views_->sensors; }

bool SimMachine::faulted() const { return state_.faulted || estop_requested_.load(); }

void SimMachine::estop() noexcept { estop_requested_.store(true); }

void SimMachine::latch(const std::string& why) {
  pending_.reset();  // the motion under way did not complete
  state_.faulted = true;
  state_.fault = why;
  if (!state_path_.empty()) persist();
}

void SimMachine::persist() const {
  if (!state_path_.empty()) diag::write_file_atomic(state_path_, to_json(state_));
}

void SimMachine::run(const Motion& m) {
  if (estop_requested_.exchange(false)) latch("emergency stop");
  if (auto why = refusal(state_, m)) {
    const std::string what = fmt::format("machine refused `{}`: {}", describe(m), *why);
    if (!state_.faulted) latch(what);
    throw Fault(what);
  }
  const double dur = duration_s(state_, m, profile_);
  if (speed_ > 0 && dur > 0) {
    // Sleep in slices so that an emergency stop halts the motion part-way, as a real one would.
    using clock = std::chrono::steady_clock;
    const auto until = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(dur / speed_));
    while (clock::now() < until) {
      if (estop_requested_.exchange(false)) {
        latch(fmt::format("emergency stop during `{}`", describe(m)));
        throw Fault(state_.fault);
      }
      const clock::duration left = until - clock::now();
      const clock::duration slice = std::chrono::milliseconds(20);
      std::this_thread::sleep_for(left < slice ? left : slice);
    }
  }
  const double advance = clock_advance_s(state_, m, profile_);
  state_ = apply(std::move(state_), m);
  state_.clock_s += advance;
}

// Reset and home are saved as soon as they are done, since they change what the machine is
// (no longer faulted, homed, counters zeroed) even when no commit follows. The save carries
// the tag announced by tag_next(), so that the effect and "done" are one atomic write: a
// kill before it leaves the state before the motion with the previous tag (the motion is
// redone on resume), a kill after it leaves the state after the motion with its tag (the
// motion is not repeated). Saving the effect with the old tag would make resume home twice.
void SimMachine::save_with_pending_tag() {
  if (pending_) state_.last = *pending_;
  pending_.reset();
  persist();
}

void SimMachine::reset() {
  estop_requested_.store(false);
  run(Motion::make_reset());
  save_with_pending_tag();
}

void SimMachine::home(Side shuttle_side) {
  run(Motion::make_home(shuttle_side));
  save_with_pending_tag();
}

void SimMachine::park() { run(Motion::make_park()); }

void SimMachine::tag_next(const MotionTag& tag) { pending_ = tag; }

void SimMachine::commit(const MotionTag& tag) {
  pending_.reset();
  state_.last = tag;
  persist();
}

void SimMachine::restore(const MachineState& s) {
  WEAVE_ASSERT(s.warps == profile_.warps, "restored state has another warp count");
  state_ = s;
  persist();
}

}  // namespace weave::hal
