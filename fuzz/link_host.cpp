// Fuzz target `link_host`: the MCU link as the host reads it: the streaming frame parser and every
// message decoder on the frames it accepts; the input is read by link_stream (raw bytes, or frames given a correct CRC).
#include <cstdint>
#include <cstdlib>

#include "link_stream.hpp"
#include "weave/protocol/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* input, std::size_t input_size) {
  const auto stream = weave::fuzz::link_stream(input, input_size);
  const std::uint8_t* data = stream.data();
  const std::size_t size = stream.size();
  namespace proto = weave::protocol;
  proto::Parser parser;
  auto decode = [](const proto::Frame& f) {
    if (f.len > proto::kMaxPayload) std::abort();
    std::uint32_t nonce = 0;
    proto::Hello h;
    proto::HelloReply hr;
    proto::Config c;
    proto::MotionCmd m;
    proto::Status s;
    proto::Tag t;
    proto::CountersReq cq;
    proto::CountersReply cr;
    proto::NakInfo n;
    (void)proto::get(f, h);
    (void)proto::get(f, hr);
    (void)proto::get(f, c);
    if (proto::get(f, m) && m.width > proto::kMaxWarps) std::abort();
    (void)proto::get(f, s);
    (void)proto::get(f, t);
    (void)proto::get(f, cq);
    if (proto::get(f, nonce, cr) && cr.count > proto::kCountersPerFrame) std::abort();
    (void)proto::get(f, nonce, n);
    (void)proto::get_ack(f, nonce);
    (void)proto::reply_nonce(f, nonce);
    // A decoded frame encodes back to bytes that parse as the same frame.
    std::uint8_t out[proto::kMaxFrame];
    const std::size_t k = proto::encode(f, out);
    proto::Parser again;
    proto::Parser::Result r = proto::Parser::Result::none;
    for (std::size_t i = 0; i < k; ++i) r = again.feed(out[i]);
    if (r != proto::Parser::Result::frame || again.frame().type != f.type || again.frame().seq != f.seq ||
        again.frame().len != f.len)
      std::abort();
  };
  for (std::size_t i = 0; i < size; ++i) {
    auto r = parser.feed(data[i]);
    while (r != proto::Parser::Result::none) {
      if (r == proto::Parser::Result::frame) decode(parser.frame());
      r = parser.more();
    }
  }
  return 0;
}
