// The shuttle capability: left and right rods push the shuttle through the shed while rotating it to pay out weft (Sec. 3.4).
#pragma once

#include "weave/hal/types.hpp"

namespace weave::hal {

class Shuttle {
public:
  virtual ~Shuttle() = default;
  /// Where the shuttle rests (caught by a shuttle limiter). Never blocks, never faults.
  virtual Side side() const = 0;
  /// Pushes the shuttle to side `to` with the rod on the other side, rotating it so that
  /// `weft_mm` (>= 0, millimetres) of weft is paid out, then returns the rod. Blocks until
  /// the shuttle limiter on side `to` has caught the shuttle (prototype: ~24 s with the
  /// weft tightening). Needs an open shed (platform up), the reed back near the heddles,
  /// the limiters open, the reed blade released, the clamp pressing and the shuttle on the
  /// opposite side; otherwise throws Fault (and latches).
  virtual void travel(Side to, double weft_mm) = 0;
};

}  // namespace weave::hal
