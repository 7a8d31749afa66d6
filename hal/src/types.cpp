// Names and small helpers for the HAL value types.
#include "weave/hal/sensors.hpp"
#include "weave/hal/types.hpp"

namespace weave::hal {

std::string bits_text(const WarpBits& bits) {
  std::string s;
  s.reserve(bits.size());
  for (auto b : bits) s.push_back(b ? '1' : '0');
  return s;
}

int count_selected(const WarpBits& bits) {
  int n = 0;
  for (auto b : bits) n += b ? 1 : 0;
  return n;
}

std::string_view name(Platform p) { return p == Platform::up ? "up" : "down"; }

std::string_view name(ReedPos p) {
  switch (p) {
    case ReedPos::near_heddle: return "near-heddle";
    case ReedPos::middle: return "middle";
    case ReedPos::under_clamp: return "under-clamp";
  }
  return "?";
}

std::string_view name(Side s) { return s == Side::left ? "left" : "right"; }

std::string_view name(Sensor s) {
  switch (s) {
    case Sensor::platform_top: return "platform-top";
    case Sensor::reed_home: return "reed-home";
    case Sensor::limiters_closed: return "limiters-closed";
    case Sensor::clamp_down: return "clamp-down";
    case Sensor::shuttle_left: return "shuttle-left";
    case Sensor::shuttle_right: return "shuttle-right";
  }
  return "?";
}

}  // namespace weave::hal
