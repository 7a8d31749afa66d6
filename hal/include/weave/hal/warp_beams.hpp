// The warp-beam capability: one stepper-driven beam per warp that releases or pulls thread (paper Sec. 3.2).
#pragma once

#include "weave/hal/types.hpp"

namespace weave::hal {

/// Controls the length of every warp thread individually.
class WarpBeams {
public:
  virtual ~WarpBeams() = default;
  /// Number of beams (one per warp). Never blocks, never faults.
  virtual int beams() const = 0;
  /// Releases `length_mm` (> 0, millimetres of thread) from every beam selected in
  /// `selected`, all steppers moving together. Blocks until every stepper has finished
  /// (prototype: ~1.5 s per mm). An empty selection returns at once. Legal only with the
  /// limiters open, the reed blade released and the clamp holding the fabric; otherwise,
  /// or if a selection is wider than beams(), throws Fault (and latches).
  virtual void release(const WarpBits& selected, double length_mm) = 0;
  /// Pulls `length_mm` back onto every selected beam; same blocking, interlocks and
  /// faults as release(). A beam cannot pull back more than it has paid out since homing.
  virtual void pull(const WarpBits& selected, double length_mm) = 0;
};

}  // namespace weave::hal
