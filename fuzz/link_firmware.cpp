// Fuzz target `link_firmware`: the MCU link as the firmware reads it: bytes into the portable core
// (parser, exactly-once queue, motion decoding, interlocks, executor), with time passing between bytes;
// the input is read by link_stream (raw bytes, or frames given a correct CRC).
#include <cstdint>
#include <cstdlib>

#include "link_stream.hpp"
#include "weave/firmware/core.hpp"

namespace {

// A board whose actuators finish once their time has passed and whose link swallows the replies.
class FuzzBoard final : public weave::firmware::Board {
public:
  void send(const std::uint8_t* data, std::size_t n) override {
    if (n > weave::protocol::kMaxFrame || (n && !data)) std::abort();
  }
  void start(const weave::protocol::MotionCmd&, std::uint64_t duration_us, std::uint64_t now_us) override {
    act_.start(duration_us, now_us);
  }
  bool finished(std::uint64_t now_us) override { return act_.finished(now_us); }
  void stop_all() override { act_.stop_all(); }

private:
  weave::firmware::EmulatedActuators act_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* input, std::size_t input_size) {
  const auto stream = weave::fuzz::link_stream(input, input_size);
  const std::uint8_t* data = stream.data();
  const std::size_t size = stream.size();
  FuzzBoard board;
  weave::firmware::BoardInfo info;
  weave::firmware::Core core(board, info, 0x12345678u);
  std::uint64_t now = 0;
  for (std::size_t i = 0; i < size; ++i) {
    core.receive(data[i], now);
    // Time advances 1 ms per byte, and 10 s after each sync byte: motions complete and the
    // watchdog can fire in the middle of a stream.
    now += data[i] == weave::protocol::kSync ? 10'000'000 : 1'000;
    core.poll(now);
  }
  (void)core.status();
  return 0;
}
