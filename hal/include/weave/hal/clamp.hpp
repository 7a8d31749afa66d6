// The fabric-clamp capability: presses and holds the woven fabric on the collection platform (Sec. 3.3).
#pragma once

namespace weave::hal {

class Clamp {
public:
  virtual ~Clamp() = default;
  /// Presses (true) or lifts (false) the clamp. Blocks until the clamp sensor confirms
  /// (~2 s); already there returns at once. Lifting is legal only while the reed's middle
  /// blade holds the warps (otherwise the fabric would lose its tension); pressing while
  /// the reed is under the clamp is what locks a new row in. Throws Fault on refusal.
  virtual void set_pressing(bool pressing) = 0;
};

}  // namespace weave::hal
