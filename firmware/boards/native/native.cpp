// Board `native`: runs the portable core against a file descriptor with the host's monotonic clock.
#include "native.hpp"

#include <cerrno>
#include <chrono>
#include <poll.h>
#include <random>
#include <unistd.h>

namespace weave::firmware {

namespace {

uint64_t now_us() {
  using namespace std::chrono;
  return static_cast<uint64_t>(duration_cast<microseconds>(steady_clock::now().time_since_epoch()).count());
}

uint32_t fresh_nonce() {
  std::random_device rd;
  uint32_t n = 0;
  while (n == 0) n = rd();
  return n;
}

}  // namespace

struct NativeMcu::Impl final : Board {
  int fd = -1;
  EmulatedActuators actuators;
  BoardInfo info;
  Core core;
  explicit Impl(const BoardInfo& i) : info(i), core(*this, i, fresh_nonce()) {}
  void send(const uint8_t* data, size_t n) override {
    while (n > 0 && fd >= 0) {
      const ssize_t w = ::write(fd, data, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) return;  // the host went away; the MCU keeps running
      data += w;
      n -= static_cast<size_t>(w);
    }
  }
  void start(const protocol::MotionCmd&, uint64_t duration_us, uint64_t now) override { actuators.start(duration_us, now); }
  bool finished(uint64_t now) override { return actuators.finished(now); }
  void stop_all() override { actuators.stop_all(); }
};

NativeMcu::NativeMcu(uint16_t warps) {
  BoardInfo info;
  info.board = protocol::Board::native;
  info.warps = warps;
  impl_ = std::make_unique<Impl>(info);
}

NativeMcu::~NativeMcu() = default;

void NativeMcu::serve(int fd, const std::atomic<bool>& stop) {
  impl_->fd = fd;
  uint8_t buf[512];
  while (!stop.load()) {
    if (reset_requested_.exchange(false)) {
      const BoardInfo info = impl_->info;
      impl_ = std::make_unique<Impl>(info);
      impl_->fd = fd;
      resets_done_.fetch_add(1);
    }
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, 1);
    if (r > 0) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) break;
      for (ssize_t i = 0; i < n; ++i) impl_->core.receive(buf[i], now_us());
    }
    impl_->core.poll(now_us());
  }
  impl_->fd = -1;
}

}  // namespace weave::firmware
