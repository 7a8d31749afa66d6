// Test helper: wait for a condition, bounded only so that a hang fails instead of blocking the suite.
#pragma once

#include <chrono>
#include <functional>
#include <thread>

namespace weave::test {

/// Polls `done` until it holds; false after `bound` (only a hang gets there: no test relies on it).
inline bool eventually(const std::function<bool()>& done, std::chrono::seconds bound = std::chrono::seconds(120)) {
  const auto until = std::chrono::steady_clock::now() + bound;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace weave::test
