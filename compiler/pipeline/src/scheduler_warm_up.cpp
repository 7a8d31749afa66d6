// The parallel scheduler's set-up on a thread of its own (weave compile runs it beside the front end).
#include "weave/pipeline/scheduler_warm_up.hpp"

#include <system_error>
#include <utility>

#include <tbb/parallel_invoke.h>

namespace weave::pipeline {

SchedulerWarmUp::SchedulerWarmUp() : SchedulerWarmUp([] { tbb::parallel_invoke([] {}, [] {}); }) {}

SchedulerWarmUp::SchedulerWarmUp(std::function<void()> warm) {
  try {
    thread_ = std::thread([warm = std::move(warm)] {
      // Escaping the thread, an exception would end the process (std::terminate): dropped here,
      // the passes' first parallel call meets it again and reports it.
      try {
        warm();
      } catch (...) {
      }
    });
  } catch (const std::system_error&) {
    // No thread to be had: the passes set the scheduler up themselves.
  }
}

SchedulerWarmUp::~SchedulerWarmUp() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace weave::pipeline
