// The pin map: role names, the default Raspberry Pi wiring, and the JSON reader that refuses what it does not know.
#include "weave/hal/gpio/pin_map.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "weave/diag/diagnostics.hpp"
#include "weave/diag/file_text.hpp"

namespace weave::hal::gpio {

namespace {

constexpr std::array<std::string_view, kRoles> kRoleNames{
    "sol_data",   "sol_clock",     "sol_latch",      "sol_clear",      "beam_data",    "beam_clock",   "beam_latch",
    "beam_step",  "platform_step", "reed_step",      "shuttle_step", "weft_step",    "motor_dir",
    "motor_enable", "blade_hold",  "limiters_close", "clamp_press",  "platform_top", "reed_home",
    "limiters_closed", "clamp_down", "shuttle_left", "shuttle_right", "estop"};

// BCM numbering of the Raspberry Pi 40-pin header (line names of gpiochip0 on Raspberry Pi OS).
constexpr std::array<int, kRoles> kDefaultBcm{17, 27, 22, 7, 23, 24, 25, 5, 6, 12, 13, 19, 26, 16,
                                              20, 21, 18, 4,  14, 15, 8, 9,  10, 11};

using json = nlohmann::json;

[[noreturn]] void bad(const std::string& path, const std::string& key, const std::string& why) {
  throw diag::UserError(fmt::format("{}: pin map key `{}`: {}", path, key, why));
}

void check_keys(const json& obj, const std::string& path, const std::string& where,
                std::initializer_list<std::string_view> known) {
  if (!obj.is_object()) bad(path, where, "must be an object");
  for (const auto& [k, v] : obj.items()) {
    bool ok = false;
    for (auto n : known) ok = ok || n == k;
    if (!ok) {
      std::string list;
      for (auto n : known) list += fmt::format("{}{}", list.empty() ? "" : ", ", n);
      bad(path, where.empty() ? k : where + "." + k, fmt::format("unknown key (known: {})", list));
    }
  }
}

double positive(const json& v, const std::string& path, const std::string& key) {
  if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>()))
    bad(path, key, "must be a number greater than 0");
  return v.get<double>();
}

std::int64_t positive_int(const json& v, const std::string& path, const std::string& key) {
  if (!v.is_number_integer() || v.get<std::int64_t>() <= 0) bad(path, key, "must be an integer greater than 0");
  return v.get<std::int64_t>();
}

std::string line_text(const json& v, const std::string& path, const std::string& key) {
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return std::to_string(v.get<std::int64_t>());
  if (v.is_string() && !v.get<std::string>().empty()) return v.get<std::string>();
  bad(path, key, "must be a line offset (integer >= 0) or a line name (string)");
}

void read_axis(const json& j, Axis& a, const std::string& path, const std::string& where, bool travel,
               std::initializer_list<std::string_view> extra_keys) {
  std::vector<std::string_view> known{"start_hz", "max_hz", "accel_hz_per_s"};
  if (travel) known.push_back("travel_steps");
  known.insert(known.end(), extra_keys.begin(), extra_keys.end());
  if (!j.is_object()) bad(path, where, "must be an object");
  for (const auto& [k, v] : j.items()) {
    bool ok = false;
    for (auto n : known) ok = ok || n == k;
    if (!ok) bad(path, where + "." + k, "unknown key");
  }
  if (j.contains("travel_steps")) a.travel_steps = static_cast<int>(positive_int(j["travel_steps"], path, where + ".travel_steps"));
  if (j.contains("start_hz")) a.start_hz = positive(j["start_hz"], path, where + ".start_hz");
  if (j.contains("max_hz")) a.max_hz = positive(j["max_hz"], path, where + ".max_hz");
  if (j.contains("accel_hz_per_s")) a.accel_hz_per_s = positive(j["accel_hz_per_s"], path, where + ".accel_hz_per_s");
  if (a.max_hz < a.start_hz) bad(path, where + ".max_hz", fmt::format("{:g} Hz is below start_hz {:g} Hz", a.max_hz, a.start_hz));
}

}  // namespace

std::string_view name(Role r) { return kRoleNames[static_cast<int>(r)]; }

Role sensor_role(Sensor s) { return static_cast<Role>(static_cast<int>(Role::platform_top) + static_cast<int>(s)); }

PinMap PinMap::defaults() {
  PinMap p;
  for (int i = 0; i < kRoles; ++i) p.lines[i].line = fmt::format("GPIO{}", kDefaultBcm[i]);
  // The steppers' drivers (A4988/DRV8825) enable on a low level; the e-stop is a normally
  // closed contact to ground with a pull-up, so it reads high (active) when pressed or cut.
  p.lines[static_cast<int>(Role::motor_enable)].active_low = true;
  p.lines[static_cast<int>(Role::sol_clear)].active_low = true;  // the 74HC595's SRCLR input
  // The valves keep their pose on exit: dropping the blade or lifting the clamp out of order
  // would let the fabric lose its tension (park puts them at rest in order).
  for (Role r : {Role::blade_hold, Role::limiters_close, Role::clamp_press}) p.lines[static_cast<int>(r)].safe = Safe::keep;
  return p;
}

std::vector<LineRequest> PinMap::requests() const {
  std::vector<LineRequest> out;
  for (int i = 0; i < kRoles; ++i) {
    LineRequest r;
    r.role = std::string(name(static_cast<Role>(i)));
    r.line = lines[i].line;
    r.output = i < kOutputs;
    r.active_low = lines[i].active_low;
    r.initial = lines[i].safe == Safe::high ? 1 : 0;
    out.push_back(std::move(r));
  }
  return out;
}

PinMap PinMap::load(const std::string& path) {
  const std::string text = diag::read_input(path, diag::InputKind::pin_map);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw diag::UserError(fmt::format("{}: pin map: {}", path, diag::json_syntax_problem(text, e.byte)));
  } catch (const json::out_of_range&) {  // a number beyond double, as fuzz.profile found in profiles
    throw diag::UserError(fmt::format("{}: pin map: it holds a number too large to read", path));
  }
  PinMap p = defaults();
  check_keys(j, path, "", {"lines", "platform", "reed", "shuttle", "beams", "weft", "timing_us", "virtual"});
  if (j.contains("lines")) {
    const json& l = j["lines"];
    if (!l.is_object()) bad(path, "lines", "must be an object of role: line");
    for (const auto& [k, v] : l.items()) {
      int idx = -1;
      for (int i = 0; i < kRoles; ++i)
        if (kRoleNames[i] == k) idx = i;
      if (idx < 0) {
        std::string list;
        for (auto n : kRoleNames) list += fmt::format("{}{}", list.empty() ? "" : ", ", n);
        bad(path, "lines." + k, fmt::format("unknown role (roles: {})", list));
      }
      LineSpec& s = p.lines[idx];
      const std::string key = "lines." + k;
      if (v.is_object()) {
        check_keys(v, path, key, {"line", "active_low", "safe"});
        if (!v.contains("line")) bad(path, key, "needs `line` (offset or name)");
        s.line = line_text(v["line"], path, key + ".line");
        if (v.contains("active_low")) {
          if (!v["active_low"].is_boolean()) bad(path, key + ".active_low", "must be true or false");
          s.active_low = v["active_low"].get<bool>();
        }
        if (v.contains("safe")) {
          if (idx >= kOutputs) bad(path, key + ".safe", "only outputs have a safe value");
          const std::string sv = v["safe"].is_string() ? v["safe"].get<std::string>() : "";
          if (sv == "low") s.safe = Safe::low;
          else if (sv == "high") s.safe = Safe::high;
          else if (sv == "keep") s.safe = Safe::keep;
          else bad(path, key + ".safe", "must be \"low\", \"high\" or \"keep\"");
        }
      } else {
        s.line = line_text(v, path, key);
      }
    }
    for (int a = 0; a < kRoles; ++a)
      for (int b = a + 1; b < kRoles; ++b)
        if (p.lines[a].line == p.lines[b].line)
          bad(path, fmt::format("lines.{}", kRoleNames[b]),
              fmt::format("line `{}` is already used by `{}`", p.lines[b].line, kRoleNames[a]));
  }
  if (j.contains("platform")) read_axis(j["platform"], p.platform, path, "platform", true, {});
  if (j.contains("shuttle")) read_axis(j["shuttle"], p.shuttle, path, "shuttle", true, {});
  if (j.contains("reed")) {
    read_axis(j["reed"], p.reed, path, "reed", false, {"middle_steps", "clamp_steps"});
    if (j["reed"].contains("middle_steps")) p.reed_middle_steps = static_cast<int>(positive_int(j["reed"]["middle_steps"], path, "reed.middle_steps"));
    if (j["reed"].contains("clamp_steps")) p.reed_clamp_steps = static_cast<int>(positive_int(j["reed"]["clamp_steps"], path, "reed.clamp_steps"));
  }
  if (p.reed_clamp_steps <= p.reed_middle_steps)
    bad(path, "reed.clamp_steps", fmt::format("{} must be beyond the middle stop ({} steps)", p.reed_clamp_steps, p.reed_middle_steps));
  if (j.contains("beams")) {
    read_axis(j["beams"], p.beams, path, "beams", false, {"steps_per_mm"});
    if (j["beams"].contains("steps_per_mm")) p.beam_steps_per_mm = positive(j["beams"]["steps_per_mm"], path, "beams.steps_per_mm");
  }
  if (j.contains("weft")) {
    check_keys(j["weft"], path, "weft", {"steps_per_mm"});
    if (j["weft"].contains("steps_per_mm")) p.weft_steps_per_mm = positive(j["weft"]["steps_per_mm"], path, "weft.steps_per_mm");
  }
  if (j.contains("timing_us")) {
    const json& t = j["timing_us"];
    check_keys(t, path, "timing_us", {"data_setup", "clock_high", "latch_pulse", "step_pulse", "step_low", "dir_setup",
                                      "debounce", "poll", "solenoid_settle", "actuator_settle", "sensor_timeout"});
    auto rd = [&](const char* k, std::int64_t& dst) {
      if (t.contains(k)) dst = positive_int(t[k], path, std::string("timing_us.") + k);
    };
    rd("data_setup", p.timing.data_setup_us);
    rd("clock_high", p.timing.clock_high_us);
    rd("latch_pulse", p.timing.latch_pulse_us);
    rd("step_pulse", p.timing.step_pulse_us);
    rd("step_low", p.timing.step_low_us);
    rd("dir_setup", p.timing.dir_setup_us);
    rd("debounce", p.timing.debounce_us);
    rd("poll", p.timing.poll_us);
    rd("solenoid_settle", p.solenoid_settle_us);
    rd("actuator_settle", p.actuator_settle_us);
    rd("sensor_timeout", p.sensor_timeout_us);
  }
  if (j.contains("virtual")) {
    const json& v = j["virtual"];
    check_keys(v, path, "virtual", {"stuck_sensors"});
    if (v.contains("stuck_sensors")) {
      if (!v["stuck_sensors"].is_array()) bad(path, "virtual.stuck_sensors", "must be a list of sensor names");
      for (const auto& s : v["stuck_sensors"]) {
        bool ok = false;
        for (Sensor sn : kSensors) ok = ok || (s.is_string() && s.get<std::string>() == name(sensor_role(sn)));
        if (!ok) bad(path, "virtual.stuck_sensors", fmt::format("`{}` is not one of the six position sensors", s.dump()));
        p.virtual_stuck.push_back(s.get<std::string>());
      }
    }
  }
  return p;
}

}  // namespace weave::hal::gpio
