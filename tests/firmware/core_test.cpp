// The firmware core on the host: exactly once per sequence number, the shared interlocks refusing on the MCU, watchdog, e-stop, and fuzzed frames.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "weave/firmware/core.hpp"
#include "weave/hal/interlocks.hpp"

using namespace weave;
using namespace weave::protocol;

namespace {

struct TestBoard final : firmware::Board {
  std::vector<uint8_t> out;
  firmware::EmulatedActuators act;
  int stops = 0;
  void send(const uint8_t* d, size_t n) override { out.insert(out.end(), d, d + n); }
  void start(const MotionCmd&, uint64_t us, uint64_t now) override { act.start(us, now); }
  bool finished(uint64_t now) override { return act.finished(now); }
  void stop_all() override {
    ++stops;
    act.stop_all();
  }
};

struct Rig {
  TestBoard board;
  firmware::Core core{board, firmware::BoardInfo{}, 0xC0FFEE};
  uint64_t now = 1000;
  uint16_t seq = 1;

  std::vector<Frame> send(Frame f) {
    uint8_t b[kMaxFrame];
    const size_t n = encode(f, b);
    board.out.clear();
    for (size_t i = 0; i < n; ++i) core.receive(b[i], now);
    Parser p;
    std::vector<Frame> replies;
    for (uint8_t x : board.out)
      if (p.feed(x) == Parser::Result::frame) replies.push_back(p.frame());
    return replies;
  }
  Frame request(Frame f) {
    f.seq = seq;
    seq = next_seq(seq);
    auto r = send(f);
    REQUIRE(r.size() == 1);
    return r[0];
  }
  void configure(uint16_t watchdog_ms = 0, uint32_t us = 0) {
    Config c;
    for (auto& t : c.times_us) t = us;
    c.beam_us_per_mm = us;
    c.watchdog_ms = watchdog_ms;
    Frame f;
    put(f, c);
    CHECK(request(f).type == Type::ack);
  }
  Frame motion(hal::MotionKind kind, uint8_t arg = 0, int32_t length = 0, int width = 0) {
    MotionCmd m;
    m.kind = static_cast<uint8_t>(kind);
    m.arg = arg;
    m.length = length;
    m.width = static_cast<uint16_t>(width);
    for (int i = 0; i < width; ++i) set_bit(m.bits, i, true);
    Frame f;
    put(f, m);
    return f;
  }
};

}  // namespace

TEST_CASE("firmware core: motions need a configuration first", "[firmware]") {
  Rig r;
  const Frame reply = r.request(r.motion(hal::MotionKind::home));
  uint32_t nonce = 0;
  NakInfo n;
  REQUIRE(get(reply, nonce, n));
  CHECK(n.why == Nak::not_configured);
  CHECK(nonce == 0xC0FFEE);
}

TEST_CASE("firmware core: a duplicated frame is re-acked and never executed twice", "[firmware]") {
  Rig r;
  r.configure();
  r.request(r.motion(hal::MotionKind::home));
  Frame rel = r.motion(hal::MotionKind::release, 0, 2000, 3);
  rel.seq = r.seq;
  const auto first = r.send(rel);
  const auto again = r.send(rel);  // the host did not get the reply and retransmits
  REQUIRE(first.size() == 1);
  REQUIRE(again.size() == 1);
  CHECK(first[0].len == again[0].len);
  CHECK(r.core.counter(0) == 2000);  // paid out once
  CHECK(r.core.status().motions == 2);
  // A sequence number from the past or the future is refused, not executed.
  Frame stale = rel;
  stale.seq = static_cast<uint16_t>(r.seq + 5);
  const auto refused = r.send(stale);
  REQUIRE(refused.size() == 1);
  NakInfo n;
  uint32_t nonce = 0;
  REQUIRE(get(refused[0], nonce, n));
  CHECK(n.why == Nak::bad_seq);
  CHECK(n.expected_seq == next_seq(rel.seq));
  CHECK(r.core.counter(0) == 2000);
}

TEST_CASE("firmware core: the MCU refuses with the shared interlocks and latches", "[firmware]") {
  Rig r;
  r.configure();
  r.request(r.motion(hal::MotionKind::home));
  // The shuttle cannot travel to the side it is on (home put it on the left).
  const Frame reply = r.request(r.motion(hal::MotionKind::shuttle, 0, 1000));
  NakInfo n;
  uint32_t nonce = 0;
  REQUIRE(get(reply, nonce, n));
  CHECK(n.why == Nak::refused);
  CHECK(n.refusal == static_cast<uint8_t>(hal::interlock::Refusal::shuttle_same_side));
  CHECK(r.core.status().pose.faulted);
  CHECK(r.core.status().fault == FaultKind::refusal);
  // Latched: a legal motion is refused too, until reset.
  const Frame again = r.request(r.motion(hal::MotionKind::limiters, 1));
  REQUIRE(get(again, nonce, n));
  CHECK(n.refusal == static_cast<uint8_t>(hal::interlock::Refusal::faulted));
  CHECK(r.request(r.motion(hal::MotionKind::reset)).type == Type::status_reply);
  CHECK_FALSE(r.core.status().pose.faulted);
  CHECK_FALSE(r.core.status().pose.homed);
}

TEST_CASE("firmware core: a pull of exactly what was paid out is allowed, one unit more is refused", "[firmware]") {
  Rig r;
  r.configure();
  r.request(r.motion(hal::MotionKind::home));
  CHECK(r.request(r.motion(hal::MotionKind::release, 0, 2000, 2)).type == Type::status_reply);
  CHECK(r.request(r.motion(hal::MotionKind::pull, 0, 1000, 2)).type == Type::status_reply);
  CHECK(r.request(r.motion(hal::MotionKind::pull, 0, 1000, 2)).type == Type::status_reply);  // exactly what is left
  CHECK(r.core.counter(0) == 0);
  CHECK(r.core.counter(1) == 0);
  CHECK(r.request(r.motion(hal::MotionKind::release, 0, 500, 1)).type == Type::status_reply);
  const Frame reply = r.request(r.motion(hal::MotionKind::pull, 0, 501, 1));
  NakInfo n;
  uint32_t nonce = 0;
  REQUIRE(get(reply, nonce, n));
  CHECK(n.why == Nak::refused);
  CHECK(n.refusal == static_cast<uint8_t>(hal::interlock::Refusal::pull_more_than_paid_out));
  CHECK(n.warp == 0);
  CHECK(r.core.counter(0) == 500);  // nothing moved
}

TEST_CASE("firmware core: a silent host trips the watchdog during a motion and nothing moves after", "[firmware]") {
  Rig r;
  r.configure(100, 500000);  // every motion 0.5 s, watchdog 100 ms
  // Emulated boards run at speed 0 (instantly) until told otherwise.
  Frame speed;
  speed.seq = kOutOfBand;
  speed.type = Type::emu_config;
  Writer w{speed.payload, kMaxPayload};
  w.u32(1000);
  speed.len = static_cast<uint8_t>(w.n);
  r.send(speed);
  r.request(r.motion(hal::MotionKind::home));
  CHECK(r.core.busy());
  r.now += 150000;  // 150 ms without a frame
  r.core.poll(r.now);
  CHECK_FALSE(r.core.busy());
  CHECK(r.core.status().pose.faulted);
  CHECK(r.core.status().fault == FaultKind::watchdog);
  CHECK_FALSE(r.core.status().pose.homed);  // the interrupted home had no effect
  CHECK(r.board.stops == 1);
  const auto motions = r.core.status().motions;
  r.now += 1000000;
  r.core.poll(r.now);
  CHECK(r.core.status().motions == motions);
}

TEST_CASE("firmware core: e-stop acts at once, out of sequence", "[firmware]") {
  Rig r;
  r.configure(0, 1000000);
  r.request(r.motion(hal::MotionKind::reset));
  Frame e;
  e.seq = kOutOfBand;
  e.type = Type::estop;
  e.len = 0;
  const auto reply = r.send(e);
  REQUIRE(reply.size() == 1);
  CHECK(reply[0].type == Type::ack);
  CHECK(r.core.status().pose.faulted);
  CHECK(r.core.status().fault == FaultKind::estop);
  CHECK(r.board.stops == 1);
}

TEST_CASE("firmware core: fuzzed frames with valid CRCs never crash it or break its invariants", "[firmware][fuzz]") {
  Rig r;
  r.configure();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 20000; ++i) {
    Frame f;
    f.seq = static_cast<uint16_t>(byte(rng) < 200 ? r.seq : byte(rng) * 256 + byte(rng));
    const uint8_t types[] = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x20, 0x42};
    f.type = Type(types[byte(rng) % 9]);
    if (f.type == Type::estop && byte(rng) < 250) f.type = Type::motion;  // keep the machine mostly usable
    f.len = static_cast<uint8_t>(byte(rng) % 40);
    for (int k = 0; k < f.len; ++k) f.payload[k] = static_cast<uint8_t>(byte(rng));
    if (f.seq == r.seq) r.seq = next_seq(r.seq);
    r.send(f);
    const Status& s = r.core.status();
    // The interlocks hold on the MCU's own state: the blade never holds at the heddles.
    if (s.pose.blade_holding) REQUIRE(s.pose.reed != hal::ReedPos::near_heddle);
    REQUIRE(s.pose.warps == 100);
  }
}

TEST_CASE("firmware core: sequence numbers wrap from 0xFFFE to 0, never onto the out-of-band 0xFFFF", "[firmware]") {
  // The arithmetic itself, with literal expectations (not next_seq against itself).
  CHECK(next_seq(0) == 1);
  CHECK(next_seq(0xFFFD) == 0xFFFE);
  CHECK(next_seq(0xFFFE) == 0);
  for (uint32_t s = 0; s <= 0xFFFE; ++s) {
    const uint16_t n = next_seq(static_cast<uint16_t>(s));
    if (n == kOutOfBand || n != (s + 1) % 0xFFFF) FAIL("next_seq(" << s << ") = " << n);
  }
  // The MCU follows a host across the wrap, as a job of about 4000 rows reaches it: each
  // status request at the literal next number is answered, none is refused as out of order.
  Rig r;
  r.seq = 0xFFFB;
  r.configure();  // 0xFFFB
  r.request(r.motion(hal::MotionKind::home));  // 0xFFFC
  for (const uint16_t seq : {0xFFFD, 0xFFFE, 0x0000, 0x0001, 0x0002}) {
    INFO("seq " << seq);
    Frame f;
    f.type = Type::status;
    f.seq = seq;
    const auto replies = r.send(f);
    REQUIRE(replies.size() == 1);
    CHECK(replies[0].type == Type::status_reply);
    CHECK(replies[0].seq == seq);
  }
  // A release at the wrapped number executes once.
  Frame rel = r.motion(hal::MotionKind::release, 0, 1000, 1);
  rel.seq = 0x0003;
  REQUIRE(r.send(rel).size() == 1);
  CHECK(r.core.counter(0) == 1000);
}
