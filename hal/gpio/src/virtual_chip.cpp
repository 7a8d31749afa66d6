// The virtual chip: VCD writer plus a step-level model of the bench rig (chains, steppers, sensors).
#include "weave/hal/gpio/virtual_chip.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include <fmt/core.h>

#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::hal::gpio {

namespace {

char vcd_id(int index) { return static_cast<char>('!' + index); }

}  // namespace

VirtualChip::VirtualChip(std::string vcd_path, PinMap pins, int warps, double speed)
    : path_(std::move(vcd_path)), pins_(std::move(pins)), warps_(warps), speed_(speed) {
  const auto chain = static_cast<std::size_t>((warps_ + 7) / 8 * 8);
  sol_shift_.assign(chain, 0);
  beam_shift_.assign(chain, 0);
  beam_gate_.assign(chain, 0);
  model_.beam_steps.assign(static_cast<std::size_t>(warps_), 0);
  stuck_.assign(kRoles, false);
  for (const auto& s : pins_.virtual_stuck)
    for (Sensor sn : kSensors)
      if (name(sensor_role(sn)) == s) stuck_[static_cast<int>(sensor_role(sn))] = true;
}

VirtualChip::~VirtualChip() { release(); }

void VirtualChip::request(const std::vector<LineRequest>& lines) {
  WEAVE_ASSERT(static_cast<int>(lines.size()) == kRoles, "the virtual chip models the rig's own line set");
  lines_ = lines;
  values_.assign(lines.size(), 0);
  for (std::size_t i = 0; i < lines.size(); ++i) values_[i] = lines[i].output ? lines[i].initial : 0;
  trace_ = std::make_unique<diag::OutputStream>(path_);
  vcd_ = trace_->file();
  fmt::print(vcd_, "$comment weave GPIO bench rig, {} warps; electrical levels $end\n", warps_);
  fmt::print(vcd_, "$version weave 0.1.0 virtual chip $end\n$timescale 1us $end\n$scope module rig $end\n");
  for (std::size_t i = 0; i < lines.size(); ++i)
    fmt::print(vcd_, "$var wire 1 {} {} $end\n", vcd_id(static_cast<int>(i)), lines[i].role);
  fmt::print(vcd_, "$upscope $end\n$enddefinitions $end\n");
  update_sensors();
  fmt::print(vcd_, "#0\n$dumpvars\n");
  for (std::size_t i = 0; i < lines.size(); ++i)
    fmt::print(vcd_, "{}{}\n", values_[i] ^ (lines[i].active_low ? 1 : 0), vcd_id(static_cast<int>(i)));
  fmt::print(vcd_, "$end\n");
  try {
    trace_->flush();  // a device that refuses the trace (/dev/full) fails here, before any motion
  } catch (const diag::UserError&) {
    vcd_ = nullptr;
    trace_.reset();  // nothing to finish: release() has no trace to commit
    throw;
  }
  stamped_us_ = 0;
  real_start_ = std::chrono::steady_clock::now();
}

void VirtualChip::stamp() {
  if (stamped_us_ != t_us_) {
    fmt::print(vcd_, "#{}\n", t_us_);
    stamped_us_ = t_us_;
  }
}

void VirtualChip::change(int index, int value) {
  if (values_[index] == value) return;
  values_[index] = value;
  stamp();
  fmt::print(vcd_, "{}{}\n", value ^ (lines_[index].active_low ? 1 : 0), vcd_id(index));
}

void VirtualChip::set(const std::vector<std::pair<int, int>>& values) {
  WEAVE_ASSERT(vcd_, "set() before request()");
  std::vector<Role> rising;
  for (const auto& [index, v] : values) {
    WEAVE_ASSERT(index >= 0 && index < kOutputs, "set() on an input line");
    if (v && !values_[index]) rising.push_back(static_cast<Role>(index));
    change(index, v ? 1 : 0);
  }
  for (Role r : rising) on_rising(r);
  if (value(Role::sol_clear)) std::fill(sol_shift_.begin(), sol_shift_.end(), 0);
  update_sensors();
}

void VirtualChip::on_rising(Role r) {
  auto shift = [](std::vector<std::uint8_t>& reg, int bit) {
    reg.erase(reg.begin());
    reg.push_back(static_cast<std::uint8_t>(bit));
  };
  const bool enabled = value(Role::motor_enable) != 0;
  const int dir = value(Role::motor_dir) ? 1 : -1;
  auto move = [&](int& pos, int hi) { pos = std::clamp(pos + dir, 0, hi); };
  switch (r) {
    case Role::sol_clock:
      if (!value(Role::sol_clear)) shift(sol_shift_, value(Role::sol_data));
      break;
    case Role::sol_latch:
      model_.solenoid_frames.emplace_back(sol_shift_.begin(), sol_shift_.begin() + warps_);
      break;
    case Role::beam_clock: shift(beam_shift_, value(Role::beam_data)); break;
    case Role::beam_latch: beam_gate_ = beam_shift_; break;
    case Role::beam_step:
      if (enabled)
        for (int i = 0; i < warps_; ++i)
          if (beam_gate_[static_cast<std::size_t>(i)]) model_.beam_steps[static_cast<std::size_t>(i)] += dir;
      break;
    case Role::platform_step:
      if (enabled) move(model_.platform, pins_.platform.travel_steps);
      break;
    case Role::reed_step:
      if (enabled) move(model_.reed, pins_.reed_clamp_steps);
      break;
    case Role::shuttle_step:
      if (enabled) move(model_.shuttle, pins_.shuttle.travel_steps);
      break;
    case Role::weft_step:
      if (enabled) ++model_.weft_steps;  // its driver's DIR is tied: it only pays out
      break;
    default: break;
  }
}

void VirtualChip::update_sensors() {
  auto put = [&](Role r, bool on) {
    const int i = static_cast<int>(r);
    change(i, on && !stuck_[i] ? 1 : 0);
  };
  put(Role::platform_top, model_.platform >= pins_.platform.travel_steps);
  put(Role::reed_home, model_.reed <= 0);
  put(Role::limiters_closed, value(Role::limiters_close) != 0);
  put(Role::clamp_down, value(Role::clamp_press) != 0);
  put(Role::shuttle_left, model_.shuttle <= 0);
  put(Role::shuttle_right, model_.shuttle >= pins_.shuttle.travel_steps);
}

void VirtualChip::press_estop(bool pressed) { change(static_cast<int>(Role::estop), pressed ? 1 : 0); }

int VirtualChip::get(int index) {
  WEAVE_ASSERT(index >= 0 && index < static_cast<int>(values_.size()), "get() on a line that was not requested");
  return values_[index];
}

void VirtualChip::hold(std::int64_t us) {
  t_us_ += us;
  if (speed_ <= 0) return;
  // Paced against the trace clock as a whole: sleeping for each microsecond hold would cost
  // a system call's time every time and fall behind.
  const auto target = real_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double, std::micro>(static_cast<double>(t_us_) / speed_));
  if (target - std::chrono::steady_clock::now() > std::chrono::milliseconds(1)) std::this_thread::sleep_until(target);
}

void VirtualChip::pace(std::int64_t us) {
  if (speed_ > 0) hold(us);
}

void VirtualChip::release() noexcept {
  if (!vcd_) return;
  t_us_ += 1;
  stamp();
  vcd_ = nullptr;
  try {
    trace_->commit();
  } catch (const diag::UserError& e) {
    fmt::print(stderr, "weave: virtual chip: could not finish the trace: {}\n", e.diagnostics().str());
  }
  trace_.reset();
}

}  // namespace weave::hal::gpio
