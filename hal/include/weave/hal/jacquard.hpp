// The jacquard capability: 100 solenoid-selected hooks and a lifting platform on screws (paper Sec. 3.1).
#pragma once

#include "weave/hal/types.hpp"

namespace weave::hal {

/// Forms the shed. Hooks hang on needles; a solenoid pulls its hook over a knife
/// while the platform is down, and raising the platform lifts the caught hooks
/// (and their warps). All methods may be called from the runtime thread only.
class Jacquard {
public:
  virtual ~Jacquard() = default;
  /// Number of hooks/solenoids (one per warp). Never blocks, never faults.
  virtual int hooks() const = 0;
  /// Drives the platform screws to `to`. Blocks until the platform sensor confirms
  /// the position (prototype: ~4 s each way). Moving to where it already is returns at
  /// once. Throws Fault (and latches) if an interlock forbids it (reed blade holding the
  /// warps, limiters closed, reed away from the heddles) or the machine is faulted.
  virtual void move_platform(Platform to) = 0;
  /// Energises solenoid i+1 where bits[i] == 1 and releases the others; bits beyond
  /// hooks() are refused. Only legal with the platform down (hooks over the knives).
  /// Blocks until the needles have settled (~0.5 s). Throws Fault on refusal.
  virtual void set_solenoids(const WarpBits& bits) = 0;
};

}  // namespace weave::hal
