// The parallel scheduler set up on a thread of its own while the caller does serial work (weave compile's front end).
#pragma once

#include <functional>
#include <thread>

namespace weave::pipeline {

/// Sets TBB's scheduler up (its first parallel call loads its allocator, reads the cores and
/// starts its workers: about 0.8 ms) on a thread started by the constructor, so that the passes
/// that run after the caller's serial work find it ready; the destructor joins the thread
/// (bench/notes.md, issue 23 stop 34). Never throws and never ends the process: what the set-up
/// throws on its thread (TBB's std::runtime_error when it cannot start its workers) is caught
/// there and dropped, as the passes' first parallel call meets it again and reports it; when no
/// thread can be started, nothing is set up and the passes set the scheduler up themselves.
class SchedulerWarmUp {
 public:
  SchedulerWarmUp();
  /// The same with `warm` as the set-up (a test gives one that throws).
  explicit SchedulerWarmUp(std::function<void()> warm);
  ~SchedulerWarmUp();
  SchedulerWarmUp(const SchedulerWarmUp&) = delete;
  SchedulerWarmUp& operator=(const SchedulerWarmUp&) = delete;

 private:
  std::thread thread_;
};

}  // namespace weave::pipeline
