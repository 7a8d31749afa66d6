// The position-sensor capability: the machine's six end-stop/position sensors (Sec. 3.5).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace weave::hal {

/// The prototype's six position sensors.
enum class Sensor : std::uint8_t {
  platform_top,    ///< jacquard platform at its upper stop
  reed_home,       ///< reed at its rest stop near the heddles
  limiters_closed, ///< both limiters closed
  clamp_down,      ///< fabric clamp pressing
  shuttle_left,    ///< shuttle caught by the left shuttle limiter
  shuttle_right,   ///< shuttle caught by the right shuttle limiter
};
inline constexpr std::array<Sensor, 6> kSensors{Sensor::platform_top, Sensor::reed_home, Sensor::limiters_closed,
                                                Sensor::clamp_down,   Sensor::shuttle_left, Sensor::shuttle_right};
std::string_view name(Sensor s);

class Sensors {
public:
  virtual ~Sensors() = default;
  /// The sensor's current reading (true = triggered). Never blocks on motion (an MCU
  /// link may wait one round trip); works while faulted (sensors are how a fault is
  /// diagnosed). Throws Fault only if the machine cannot be reached.
  virtual bool read(Sensor s) const = 0;
};

}  // namespace weave::hal
