// Tests of the scheduler's warm-up beside the front end: what its thread throws stays on it.
#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>

#include <tbb/parallel_invoke.h>

#include "weave/pipeline/scheduler_warm_up.hpp"

using namespace weave;

TEST_CASE("scheduler warm-up: a set-up that throws on its thread (TBB that cannot start its workers) is dropped "
          "there, not the process's end",
          "[pipeline][warm_up]") {
  std::atomic<int> ran{0};
  {
    // Escaping its thread, this would call std::terminate and end the test executable.
    const pipeline::SchedulerWarmUp warm([&] {
      ++ran;
      throw std::runtime_error("cannot start the workers");
    });
  }
  CHECK(ran == 1);  // the destructor joined the thread
  {
    const pipeline::SchedulerWarmUp warm([&] { ++ran; });
  }
  CHECK(ran == 2);
  // The real set-up, then a parallel call as the passes make it.
  { const pipeline::SchedulerWarmUp warm; }
  int left = 0, right = 0;
  tbb::parallel_invoke([&] { left = 1; }, [&] { right = 2; });
  CHECK(left + right == 3);
}
