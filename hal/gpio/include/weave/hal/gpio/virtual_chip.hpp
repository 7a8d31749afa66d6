// The virtual chip: the Lines interface without hardware; it writes every line change to a VCD and models the rig's mechanics.
#pragma once

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "weave/diag/atomic_file.hpp"
#include "weave/hal/gpio/lines.hpp"
#include "weave/hal/gpio/pin_map.hpp"

namespace weave::hal::gpio {

/// What the modelled rig has done (for tests): positions in steps, every latched frame.
struct RigModel {
  int platform = 0;                        ///< steps above the bottom stop
  int reed = 0;                            ///< steps from the home stop towards the clamp
  int shuttle = 0;                         ///< steps from the left stop
  std::vector<long> beam_steps;            ///< per warp: release steps minus pull steps
  long weft_steps = 0;
  std::vector<std::vector<std::uint8_t>> solenoid_frames;  ///< each latched solenoid state, warp 1 first
};

/// A chip of `warps` warps wired as `pins` says. Every output change and every sensor change
/// goes to `vcd_path` (IEEE 1364 VCD, timescale 1 us, one wire per role named after it,
/// electrical levels), through diag::OutputStream: judged when the lines are requested (a
/// folder refused, a device written in place, and one that refuses the header, such as
/// /dev/full, refused then), written to `vcd_path.tmp` and renamed over `vcd_path` on release().
/// Mechanics: a STEP rising edge with the drivers enabled moves its axis one step in
/// motor_dir's direction (beams: the ones the beam chain gates), up to the axis' end stops;
/// the position sensors answer from the positions (limiters and clamp from their valve
/// outputs), except those in pins.virtual_stuck, which never trigger. The 74HC595 chains
/// shift on the clock's rising edge and latch on sol_latch/beam_latch's rising edge; the
/// solenoid chain clears while sol_clear is active. With speed 0 only hold() advances the
/// trace clock; with speed > 0, pace() does too and both sleep for their time / speed.
class VirtualChip final : public Lines {
public:
  VirtualChip(std::string vcd_path, PinMap pins, int warps, double speed);
  ~VirtualChip() override;

  std::string chip_name() const override { return "virtual:" + path_; }
  void request(const std::vector<LineRequest>& lines) override;
  void set(const std::vector<std::pair<int, int>>& values) override;
  using Lines::set;
  int get(int index) override;
  void hold(std::int64_t us) override;
  void pace(std::int64_t us) override;
  std::int64_t now_us() const override { return t_us_; }
  void release() noexcept override;

  const RigModel& model() const { return model_; }
  /// Presses (true) or releases the emergency-stop button: the `estop` input follows.
  void press_estop(bool pressed);

private:
  void change(int index, int value);
  void on_rising(Role r);
  void update_sensors();
  void stamp();
  int value(Role r) const { return values_[static_cast<int>(r)]; }
  std::string path_;
  PinMap pins_;
  int warps_;
  double speed_;
  std::vector<LineRequest> lines_;
  std::vector<int> values_;
  std::vector<std::uint8_t> sol_shift_, beam_shift_, beam_gate_;
  std::vector<bool> stuck_;
  RigModel model_;
  std::unique_ptr<diag::OutputStream> trace_;  // the VCD; written through diag's atomic writer
  std::FILE* vcd_ = nullptr;                    // trace_'s stream while the lines are held
  std::int64_t t_us_ = 0;
  std::int64_t stamped_us_ = -1;
  std::chrono::steady_clock::time_point real_start_ = std::chrono::steady_clock::now();
};

}  // namespace weave::hal::gpio
