// The machine a benchmark ran on (CPU, cores, load) and a fixed reference workload to normalise its times by.
#pragma once

#include <stdlib.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <queue>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace weave::bench {

/// The CPU model (first `model name` of /proc/cpuinfo, "unknown CPU" without one) and the cores the
/// process may use.
struct Machine {
  std::string cpu = "unknown CPU";
  unsigned cores = 0;
};

inline Machine this_machine() {
  Machine m;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      if (auto at = line.find(':'); at != std::string::npos && at + 2 <= line.size()) m.cpu = line.substr(at + 2);
      break;
    }
  m.cores = std::thread::hardware_concurrency();
  return m;
}

/// The 1-minute load average now (-1 when the system does not say).
inline double load_now() {
  double load[3] = {0, 0, 0};
  return getloadavg(load, 3) < 1 ? -1 : load[0];
}

/// "AMD EPYC, 2 cores, load 0.4 before, 1.1 after".
inline std::string machine_line(const Machine& m, double load_before, double load_after) {
  return fmt::format("{}, {} cores, load average {:.1f} before, {:.1f} after", m.cpu, m.cores, load_before, load_after);
}

/// The reference workload, on one core, in seconds: Dijkstra with std::priority_queue over a fixed
/// 512 x 512 grid graph (8 neighbours, weights from a fixed xorshift), the kind of work the field's
/// march does (a heap and scattered memory). It uses no weave code, so its time changes with the
/// machine and its load, never with weave: results divided by it compare across machines and across
/// versions. The distance sum is returned through `checksum` so that the work cannot be dropped.
inline double reference_seconds(double* checksum = nullptr) {
  constexpr int n = 512;
  std::vector<float> w(static_cast<std::size_t>(n) * n);
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (auto& v : w) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    v = 1.0f + static_cast<float>(x >> 40) / static_cast<float>(1u << 24);
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> d(w.size(), 1e300);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  d[0] = 0;
  heap.emplace(0.0, 0);
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[static_cast<std::size_t>(v)]) continue;
    const int r = v / n, c = v % n;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        const int rr = r + dr, cc = c + dc;
        if ((dr == 0 && dc == 0) || rr < 0 || cc < 0 || rr >= n || cc >= n) continue;
        const int u = rr * n + cc;
        const double du = dv + (dr != 0 && dc != 0 ? 1.4142135623730951 : 1.0) * w[static_cast<std::size_t>(u)];
        if (du < d[static_cast<std::size_t>(u)]) d[static_cast<std::size_t>(u)] = du, heap.emplace(du, u);
      }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (checksum) {
    double sum = 0;
    for (double v : d) sum += v;
    *checksum = sum;
  }
  return s;
}

}  // namespace weave::bench
