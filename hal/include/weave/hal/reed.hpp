// The reed capability: three blades moved between three stops; the middle blade shifts to hold the warps (Sec. 3.3).
#pragma once

#include "weave/hal/types.hpp"

namespace weave::hal {

/// The front and back blades are fixed; the middle blade shifts along the weft (eccentric
/// wheels) to catch every warp. The whole reed travels between ReedPos stops.
class Reed {
public:
  virtual ~Reed() = default;
  /// Moves the reed to `to`. Blocks until the reed's position sensor/stepper count confirms
  /// it (prototype: 3 s to the middle, 4 s under the clamp, 6 s back). Moving past the
  /// limiters (between near_heddle and the other stops) needs the limiters open; pushing
  /// under the clamp needs the middle blade holding and the clamp lifted; leaving
  /// under_clamp or moving while holding the warps is refused. Throws Fault on refusal.
  virtual void move_to(ReedPos to) = 0;
  /// Shifts the middle blade: `hold` = true catches all warps (legal only at the middle
  /// stop with the limiters closed, so every warp is at one level); false releases them.
  /// Blocks ~2 s. Throws Fault on refusal.
  virtual void shift_middle_blade(bool hold) = 0;
};

}  // namespace weave::hal
