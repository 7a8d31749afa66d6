// Machine faults: what a backend throws when it refuses or fails a motion.
#pragma once

#include <stdexcept>
#include <string>

namespace weave::hal {

/// Thrown by any motion method of any backend when the machine cannot or will not
/// perform it: an interlock refused it (machine-side check), a sensor disagreed, the
/// link broke, or the machine was already faulted. The backend latches the fault:
/// every later motion throws Fault too until Machine::reset() succeeds.
/// A Fault is neither a user error nor a bug: the runtime stops the job safely and
/// reports it (the journal lets the job be resumed after the machine is fixed).
class Fault : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

}  // namespace weave::hal
