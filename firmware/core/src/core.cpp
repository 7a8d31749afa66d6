// The firmware core: frames in, exactly-once execution, interlocked motions, counters, watchdog and e-stop.
#include "weave/firmware/core.hpp"

namespace weave::firmware {

using namespace weave::protocol;
using hal::MotionKind;
namespace il = hal::interlock;

Core::Core(Board& board, const BoardInfo& info, uint32_t boot_nonce) : board_(board), info_(info) {
  st_.boot_nonce = boot_nonce;
  st_.pose.warps = info.warps;
}

namespace {

il::Move<int32_t> move_of(const MotionCmd& m) {
  il::Move<int32_t> v;
  v.kind = MotionKind(m.kind);
  v.width = m.width;
  v.length = m.length;
  v.platform = hal::Platform(m.arg & 1);
  v.reed = hal::ReedPos(m.arg <= 2 ? m.arg : 0);
  v.side = hal::Side(m.arg & 1);
  v.flag = m.arg != 0;
  return v;
}

bool arg_valid(const MotionCmd& m) {
  switch (MotionKind(m.kind)) {
    case MotionKind::reed: return m.arg <= 2;
    case MotionKind::home:
    case MotionKind::platform:
    case MotionKind::shuttle:
    case MotionKind::blade:
    case MotionKind::limiters:
    case MotionKind::clamp: return m.arg <= 1;
    default: return m.arg == 0;
  }
}

}  // namespace

uint64_t Core::duration_us(const MotionCmd& m) const {
  il::Times<uint64_t> t;
  const uint32_t* c = config_.times_us;
  t.reset = c[0];
  t.home = c[1];
  t.park = c[2];
  t.platform = c[3];
  t.solenoids = c[4];
  t.reed_to_middle = c[5];
  t.reed_under_clamp = c[6];
  t.reed_back = c[7];
  t.blade = c[8];
  t.limiters = c[9];
  t.clamp = c[10];
  t.shuttle_travel = c[11];
  bool change = false;
  bool any = false;
  for (int i = 0; i < st_.pose.warps; ++i) {
    const bool want = i < m.width && bit(m.bits, i);
    change = change || want != bit(st_.solenoids, i);
    any = any || (i < m.width && bit(m.bits, i));
  }
  const uint64_t beam = any && m.length > 0
                            ? uint64_t(m.length) * config_.beam_us_per_mm / (info_.steps_per_mm ? info_.steps_per_mm : 1)
                            : 0;
  return il::duration(st_.pose, move_of(m), t, change, beam);
}

void Core::send(const Frame& f) {
  uint8_t out[kMaxFrame];
  const size_t n = encode(f, out);
  board_.send(out, n);
}

void Core::receive(uint8_t byte, uint64_t now_us) {
  Parser::Result r = parser_.feed(byte);
  while (r != Parser::Result::none) {
    if (r == Parser::Result::frame) {
      last_rx_us_ = now_us;
      handle(parser_.frame(), now_us);
    } else {
      // A damaged frame: ask for a retransmission now rather than after the host's timeout.
      Frame reply;
      reply.seq = next_seq(last_seq_);
      nak(reply, Nak::bad_crc);
      send(reply);
    }
    r = parser_.more();
  }
}

void Core::nak(Frame& reply, Nak why, uint8_t refusal, int16_t warp) {
  NakInfo n;
  n.why = why;
  n.expected_seq = next_seq(last_seq_);
  n.refusal = refusal;
  n.warp = warp;
  put(reply, st_.boot_nonce, n);
}

void Core::status_reply(Frame& reply) {
  st_.busy = busy_;
  put(reply, st_);
}

void Core::handle(const Frame& f, uint64_t now_us) {
  Frame reply;
  reply.seq = f.seq;
  switch (f.type) {
    case Type::hello: {
      Hello h;
      if (!get(f, h)) {
        nak(reply, Nak::malformed);
        break;
      }
      HelloReply r;
      r.fw_major = kFirmwareMajor;
      r.fw_minor = kFirmwareMinor;
      r.fw_patch = kFirmwarePatch;
      r.board = info_.board;
      r.warps = info_.warps;
      r.steps_per_mm = info_.steps_per_mm;
      r.boot_nonce = st_.boot_nonce;
      r.last_seq = last_seq_;
      r.configured = st_.configured;
      put(reply, r);
      break;
    }
    case Type::estop:
      estop();
      put_ack(reply, st_.boot_nonce);
      break;
    case Type::emu_config: {
      Reader r{f.payload, f.len};
      const uint32_t speed = r.u32();
      if (!info_.emulated || !r.done()) {
        nak(reply, info_.emulated ? Nak::malformed : Nak::unknown_type);
        break;
      }
      speed_milli_ = speed;
      put_ack(reply, st_.boot_nonce);
      reply.type = Type::emu_ack;
      break;
    }
    case Type::config:
    case Type::motion:
    case Type::status:
    case Type::counters:
    case Type::commit:
    case Type::adopt:
      if (has_last_ && f.seq == last_seq_) {
        board_.send(last_reply_, last_reply_n_);  // a duplicate: re-ack, never re-execute
        return;
      }
      if (f.seq == kOutOfBand || (has_last_ && f.seq != next_seq(last_seq_))) {
        nak(reply, Nak::bad_seq);
        break;
      }
      sequenced(f, now_us, reply);
      has_last_ = true;
      last_seq_ = f.seq;
      last_reply_n_ = encode(reply, last_reply_);
      board_.send(last_reply_, last_reply_n_);
      return;
    default: nak(reply, Nak::unknown_type); break;
  }
  send(reply);
}

void Core::sequenced(const Frame& f, uint64_t now_us, Frame& reply) {
  switch (f.type) {
    case Type::status:
      if (f.len != 0) return nak(reply, Nak::malformed);
      return status_reply(reply);
    case Type::config: {
      Config c;
      if (!get(f, c)) return nak(reply, Nak::malformed);
      if (busy_) return nak(reply, Nak::busy);
      config_ = c;
      st_.configured = true;
      return put_ack(reply, st_.boot_nonce);
    }
    case Type::counters: {
      CountersReq q;
      if (!get(f, q) || q.first + q.count > st_.pose.warps) return nak(reply, Nak::malformed);
      CountersReply c;
      c.first = q.first;
      c.count = q.count;
      for (int i = 0; i < q.count; ++i) c.steps[i] = paid_[q.first + i];
      return put(reply, st_.boot_nonce, c);
    }
    case Type::commit: {
      Tag t;
      if (!get(f, t)) return nak(reply, Nak::malformed);
      if (!st_.configured) return nak(reply, Nak::not_configured);
      if (busy_) return nak(reply, Nak::busy);
      st_.last = t;
      return put_ack(reply, st_.boot_nonce);
    }
    case Type::adopt: {
      // Bookkeeping after a reset: only at rest, homed, with values a job can have.
      Adopt a;
      if (!get(f, a) || a.first + a.count > st_.pose.warps || a.weft_um < 0) return nak(reply, Nak::malformed);
      for (int i = 0; i < a.count; ++i)
        if (a.steps[i] < 0) return nak(reply, Nak::malformed);
      if (!st_.configured) return nak(reply, Nak::not_configured);
      if (busy_) return nak(reply, Nak::busy);
      if (st_.pose.faulted) return nak(reply, Nak::faulted);
      if (!st_.pose.homed) return nak(reply, Nak::refused, uint8_t(il::Refusal::not_homed));
      for (int i = 0; i < a.count; ++i) paid_[a.first + i] = a.steps[i];
      ++st_.counters_gen;
      st_.last = a.last;
      st_.motions = a.motions;
      st_.clock_us = a.clock_us;
      st_.weft_um = a.weft_um;
      st_.travels = a.travels;
      st_.beatups = a.beatups;
      return put_ack(reply, st_.boot_nonce);
    }
    case Type::motion: return motion(f, now_us, reply);
    default: return nak(reply, Nak::unknown_type);
  }
}

void Core::motion(const Frame& f, uint64_t now_us, Frame& reply) {
  MotionCmd m;
  if (!get(f, m) || m.kind >= hal::kMotionKinds || !arg_valid(m)) return nak(reply, Nak::malformed);
  if (!st_.configured) return nak(reply, Nak::not_configured);
  if (busy_) return nak(reply, Nak::busy);
  // The MCU is the last line of safety: the same interlocks as the host, on its own state.
  auto short_beam = [&](int32_t length) -> int32_t {
    for (int i = 0; i < m.width; ++i)
      if (bit(m.bits, i) && paid_[i] < length) return i;
    return -1;
  };
  const il::Verdict v = il::check(st_.pose, move_of(m), short_beam);
  if (v) {
    if (!st_.pose.faulted) latch(FaultKind::refusal, uint8_t(v.why), m.kind, int16_t(v.warp));
    return nak(reply, Nak::refused, uint8_t(v.why), int16_t(v.warp));
  }
  current_ = m;
  current_us_ = duration_us(m);
  busy_ = true;
  uint64_t real_us = 0;
  if (info_.emulated) real_us = speed_milli_ ? current_us_ * 1000 / speed_milli_ : 0;
  board_.start(m, info_.emulated ? real_us : current_us_, now_us);
  if (board_.finished(now_us)) complete(now_us);
  status_reply(reply);
}

void Core::complete(uint64_t) {
  const MotionCmd& m = current_;
  const MotionKind kind = MotionKind(m.kind);
  const bool was_homed = st_.pose.homed;
  const hal::ReedPos reed_before = st_.pose.reed;
  const il::Pose p = il::after(st_.pose, kind, hal::Platform(m.arg & 1), hal::ReedPos(m.arg), hal::Side(m.arg & 1),
                               m.arg != 0);
  st_.pose = p;
  const int n = st_.pose.warps;
  switch (kind) {
    case MotionKind::reset:
      st_.fault = FaultKind::none;
      st_.fault_refusal = 0;
      st_.fault_motion = 0;
      st_.fault_warp = -1;
      break;
    case MotionKind::home:
    case MotionKind::park:
      for (int i = 0; i < kBitmapBytes; ++i) st_.solenoids[i] = st_.lifted[i] = 0;
      if (kind == MotionKind::home && !was_homed) {
        for (int i = 0; i < n; ++i) paid_[i] = 0;
        ++st_.counters_gen;
        st_.weft_um = 0;
        st_.travels = 0;
        st_.beatups = 0;
        // The clock counts the reset that comes before every job's home (A = reset + home), as
        // the simulator and the host's estimate do, even when another session ran the reset.
        st_.clock_us = config_.times_us[0];
        st_.motions = 0;
      }
      break;
    case MotionKind::platform:
      for (int i = 0; i < kBitmapBytes; ++i) st_.lifted[i] = p.platform == hal::Platform::up ? st_.solenoids[i] : 0;
      break;
    case MotionKind::solenoids:
      for (int i = 0; i < n; ++i) set_bit(st_.solenoids, i, i < m.width && bit(m.bits, i));
      break;
    case MotionKind::release:
    case MotionKind::pull:
      for (int i = 0; i < m.width && i < n; ++i)
        if (bit(m.bits, i)) paid_[i] += kind == MotionKind::release ? m.length : -m.length;
      ++st_.counters_gen;
      break;
    case MotionKind::reed:
      if (p.reed == hal::ReedPos::under_clamp && reed_before != hal::ReedPos::under_clamp) ++st_.beatups;
      break;
    case MotionKind::shuttle:
      st_.weft_um += m.length;
      ++st_.travels;
      break;
    case MotionKind::blade:
    case MotionKind::limiters:
    case MotionKind::clamp: break;
  }
  ++st_.motions;
  st_.clock_us += current_us_;
  // The motion's effect and its tag change together: after a host crash the tag says
  // exactly which motions happened.
  st_.last = m.tag;
  busy_ = false;
}

void Core::poll(uint64_t now_us) {
  if (!busy_) return;
  if (config_.watchdog_ms && now_us - last_rx_us_ > uint64_t(config_.watchdog_ms) * 1000) {
    // The host went silent while an axis moves: stop everything, latch, keep the state.
    board_.stop_all();
    busy_ = false;
    latch(FaultKind::watchdog, 0, current_.kind, -1);
    return;
  }
  if (board_.finished(now_us)) complete(now_us);
}

void Core::estop() {
  board_.stop_all();
  const uint8_t kind = busy_ ? current_.kind : 0xFF;
  busy_ = false;  // the interrupted motion has no effect and keeps no tag
  if (!st_.pose.faulted) latch(FaultKind::estop, 0, kind, -1);
}

void Core::latch(FaultKind kind, uint8_t refusal, uint8_t motion, int16_t warp) {
  st_.pose.faulted = true;
  st_.fault = kind;
  st_.fault_refusal = refusal;
  st_.fault_motion = motion;
  st_.fault_warp = warp;
}

}  // namespace weave::firmware
