// The limiter capability: the two "sliding doors" that fix every warp at one level (Sec. 3.3).
#pragma once

namespace weave::hal {

class Limiters {
public:
  virtual ~Limiters() = default;
  /// Closes (true) or opens (false) both limiters. Blocks until the limiter sensor
  /// confirms (~2 s); already there returns at once. Opening is refused while the reed's
  /// middle blade still holds the warps (release it first). Throws Fault (and latches) on
  /// refusal, when not homed or when faulted.
  virtual void set_closed(bool closed) = 0;
};

}  // namespace weave::hal
