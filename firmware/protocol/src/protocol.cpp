// Framing, CRC, the resynchronising parser and the message codecs of the host-MCU protocol (freestanding).
#include "weave/protocol/protocol.hpp"

namespace weave::protocol {

uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc) {
  for (size_t i = 0; i < n; ++i) {
    crc = uint16_t(crc ^ (uint16_t(data[i]) << 8));
    for (int b = 0; b < 8; ++b) crc = (crc & 0x8000) ? uint16_t((crc << 1) ^ 0x1021) : uint16_t(crc << 1);
  }
  return crc;
}

const char* board_name(Board b) {
  switch (b) {
    case Board::native: return "native";
    case Board::qemu: return "qemu";
    case Board::f103: return "f103";
  }
  return "unknown";
}

size_t encode(const Frame& f, uint8_t* out) {
  const size_t len = 3 + f.len;
  out[0] = kSync;
  out[1] = uint8_t(len);
  out[2] = uint8_t(f.seq);
  out[3] = uint8_t(f.seq >> 8);
  out[4] = uint8_t(f.type);
  for (size_t i = 0; i < f.len; ++i) out[5 + i] = f.payload[i];
  const uint16_t crc = crc16(out + 1, 1 + len);
  out[2 + len] = uint8_t(crc >> 8);
  out[3 + len] = uint8_t(crc);
  return 4 + len;
}

Parser::Result Parser::feed(uint8_t byte) {
  if (n_ == 0 && byte != kSync) {
    ++errors_;  // garbage between frames; counted so that a noisy line shows
    return Result::error;
  }
  buf_[n_++] = byte;
  return scan();
}

// Looks at the buffer from its start (a SYNC). On a bad length or CRC the SYNC is dropped and
// the buffer re-scanned from the next SYNC inside it, so that a frame whose start was hidden
// in a damaged one is still found.
Parser::Result Parser::scan() {
  Result result = Result::none;
  for (;;) {
    if (n_ < 2) return result;
    const size_t len = buf_[1];
    bool bad = len < 3 || len > 3 + kMaxPayload;
    if (!bad) {
      if (n_ < 4 + len) return result;
      const uint16_t want = uint16_t((uint16_t(buf_[2 + len]) << 8) | buf_[3 + len]);
      if (crc16(buf_ + 1, 1 + len) == want) {
        frame_.seq = uint16_t(buf_[2] | (uint16_t(buf_[3]) << 8));
        frame_.type = Type(buf_[4]);
        frame_.len = uint8_t(len - 3);
        for (size_t i = 0; i < frame_.len; ++i) frame_.payload[i] = buf_[5 + i];
        const size_t used = 4 + len;
        // Bytes after the frame (none when fed byte by byte) stay buffered.
        for (size_t i = used; i < n_; ++i) buf_[i - used] = buf_[i];
        n_ -= used;
        ++frames_;
        return Result::frame;
      }
      bad = true;
    }
    ++errors_;
    result = Result::error;
    size_t next = 1;
    while (next < n_ && buf_[next] != kSync) ++next;
    for (size_t i = next; i < n_; ++i) buf_[i - next] = buf_[i];
    n_ -= next;
  }
}

namespace {

Writer writer(Frame& f, Type t) {
  f.type = t;
  f.len = 0;
  return Writer{f.payload, kMaxPayload};
}
void finish(Frame& f, const Writer& w) { f.len = uint8_t(w.ok ? w.n : 0); }
Reader reader(const Frame& f) { return Reader{f.payload, f.len}; }

void put_tag(Writer& w, const Tag& t) {
  w.i32(t.stmt);
  w.u16(uint16_t(t.motion));
}
Tag get_tag(Reader& r) {
  Tag t;
  t.stmt = r.i32();
  t.motion = int16_t(r.u16());
  return t;
}

// The job's accounting, as a Status reports it and an Adopt sets it: the same fields in the same order.
template <class M>
void put_accounting(Writer& w, const M& m) {
  put_tag(w, m.last);
  w.u32(m.motions);
  w.u64(m.clock_us);
  w.i64(m.weft_um);
  w.u32(m.travels);
  w.u32(m.beatups);
}
template <class M>
void get_accounting(Reader& r, M& m) {
  m.last = get_tag(r);
  m.motions = r.u32();
  m.clock_us = r.u64();
  m.weft_um = r.i64();
  m.travels = r.u32();
  m.beatups = r.u32();
}

// A run of beam counters (CountersReply, Adopt): first beam, count, then `count` steps of at most N.
template <size_t N>
void put_steps(Writer& w, uint16_t first, uint8_t count, const int32_t (&steps)[N]) {
  w.u16(first);
  w.u8(count);
  for (size_t i = 0; i < size_t(count) && i < N; ++i) w.i32(steps[i]);
}
template <size_t N>
bool get_steps(Reader& r, uint16_t& first, uint8_t& count, int32_t (&steps)[N]) {
  first = r.u16();
  count = r.u8();
  if (!r.ok || size_t(count) > N) return false;
  for (size_t i = 0; i < size_t(count); ++i) steps[i] = r.i32();
  return true;
}

}  // namespace

void put(Frame& f, const Hello& m) {
  Writer w = writer(f, Type::hello);
  w.u8(m.protocol);
  finish(f, w);
}
bool get(const Frame& f, Hello& m) {
  Reader r = reader(f);
  m.protocol = r.u8();
  return f.type == Type::hello && r.done();
}

void put(Frame& f, const HelloReply& m) {
  Writer w = writer(f, Type::hello_reply);
  w.u32(m.boot_nonce);
  w.u8(m.protocol);
  w.u8(m.fw_major);
  w.u8(m.fw_minor);
  w.u8(m.fw_patch);
  w.u8(uint8_t(m.board));
  w.u16(m.warps);
  w.u32(m.steps_per_mm);
  w.u16(m.last_seq);
  w.u8(m.configured ? 1 : 0);
  finish(f, w);
}
bool get(const Frame& f, HelloReply& m) {
  Reader r = reader(f);
  m.boot_nonce = r.u32();
  m.protocol = r.u8();
  m.fw_major = r.u8();
  m.fw_minor = r.u8();
  m.fw_patch = r.u8();
  m.board = Board(r.u8());
  m.warps = r.u16();
  m.steps_per_mm = r.u32();
  m.last_seq = r.u16();
  const uint8_t c = r.u8();
  m.configured = c == 1;
  return f.type == Type::hello_reply && r.done() && c <= 1 && m.warps <= kMaxWarps;
}

void put(Frame& f, const Config& m) {
  Writer w = writer(f, Type::config);
  for (uint32_t t : m.times_us) w.u32(t);
  w.u32(m.beam_us_per_mm);
  w.u16(m.watchdog_ms);
  finish(f, w);
}
bool get(const Frame& f, Config& m) {
  Reader r = reader(f);
  for (uint32_t& t : m.times_us) t = r.u32();
  m.beam_us_per_mm = r.u32();
  m.watchdog_ms = r.u16();
  return f.type == Type::config && r.done();
}

void put(Frame& f, const MotionCmd& m) {
  Writer w = writer(f, Type::motion);
  put_tag(w, m.tag);
  w.u8(m.kind);
  w.u8(m.arg);
  w.i32(m.length);
  w.u16(m.width);
  // A width beyond the bitmap (refused by get) is sent with zero bytes past it, never read past it.
  for (size_t i = 0; i < size_t(m.width + 7) / 8; ++i) w.u8(i < size_t(kBitmapBytes) ? m.bits[i] : 0);
  finish(f, w);
}
bool get(const Frame& f, MotionCmd& m) {
  Reader r = reader(f);
  m.tag = get_tag(r);
  m.kind = r.u8();
  m.arg = r.u8();
  m.length = r.i32();
  m.width = r.u16();
  if (!r.ok || m.width > kMaxWarps) return false;
  for (uint8_t& b : m.bits) b = 0;
  r.bytes(m.bits, size_t(m.width + 7) / 8);
  return f.type == Type::motion && r.done();
}

void put(Frame& f, const Status& m) {
  Writer w = writer(f, Type::status_reply);
  w.u32(m.boot_nonce);
  const hal::interlock::Pose& p = m.pose;
  w.u8(uint8_t((p.homed ? 1 : 0) | (p.faulted ? 2 : 0) | (m.busy ? 4 : 0) | (m.configured ? 8 : 0) |
               (p.blade_holding ? 16 : 0) | (p.limiters_closed ? 32 : 0) | (p.clamp_pressing ? 64 : 0)));
  w.u8(uint8_t(p.platform));
  w.u8(uint8_t(p.reed));
  w.u8(uint8_t(p.shuttle));
  w.u8(uint8_t(m.fault));
  w.u8(m.fault_refusal);
  w.u8(m.fault_motion);
  w.u16(uint16_t(m.fault_warp));
  put_accounting(w, m);
  w.u16(uint16_t(p.warps));
  w.u32(m.counters_gen);
  w.bytes(m.solenoids, kBitmapBytes);
  w.bytes(m.lifted, kBitmapBytes);
  finish(f, w);
}
bool get(const Frame& f, Status& m) {
  Reader r = reader(f);
  m.boot_nonce = r.u32();
  const uint8_t flags = r.u8();
  hal::interlock::Pose& p = m.pose;
  p.homed = flags & 1;
  p.faulted = flags & 2;
  m.busy = flags & 4;
  m.configured = flags & 8;
  p.blade_holding = flags & 16;
  p.limiters_closed = flags & 32;
  p.clamp_pressing = flags & 64;
  const uint8_t platform = r.u8(), reed = r.u8(), shuttle = r.u8();
  p.platform = hal::Platform(platform & 1);
  p.reed = hal::ReedPos(reed <= 2 ? reed : 0);
  p.shuttle = hal::Side(shuttle & 1);
  m.fault = FaultKind(r.u8());
  m.fault_refusal = r.u8();
  m.fault_motion = r.u8();
  m.fault_warp = int16_t(r.u16());
  get_accounting(r, m);
  const uint16_t warps = r.u16();
  p.warps = warps;
  m.counters_gen = r.u32();
  r.bytes(m.solenoids, kBitmapBytes);
  r.bytes(m.lifted, kBitmapBytes);
  return f.type == Type::status_reply && r.done() && !(flags & 128) && platform <= 1 && reed <= 2 && shuttle <= 1 &&
         uint8_t(m.fault) <= 4 && warps <= kMaxWarps;
}

void put(Frame& f, const Tag& m) {
  Writer w = writer(f, Type::commit);
  put_tag(w, m);
  finish(f, w);
}
bool get(const Frame& f, Tag& m) {
  Reader r = reader(f);
  m = get_tag(r);
  return f.type == Type::commit && r.done();
}

void put(Frame& f, const CountersReq& m) {
  Writer w = writer(f, Type::counters);
  w.u16(m.first);
  w.u8(m.count);
  finish(f, w);
}
bool get(const Frame& f, CountersReq& m) {
  Reader r = reader(f);
  m.first = r.u16();
  m.count = r.u8();
  return f.type == Type::counters && r.done() && m.count <= kCountersPerFrame;
}

void put(Frame& f, const Adopt& m) {
  Writer w = writer(f, Type::adopt);
  put_accounting(w, m);
  put_steps(w, m.first, m.count, m.steps);
  finish(f, w);
}
bool get(const Frame& f, Adopt& m) {
  Reader r = reader(f);
  get_accounting(r, m);
  return get_steps(r, m.first, m.count, m.steps) && f.type == Type::adopt && r.done();
}

void put(Frame& f, uint32_t nonce, const CountersReply& m) {
  Writer w = writer(f, Type::counters_reply);
  w.u32(nonce);
  put_steps(w, m.first, m.count, m.steps);
  finish(f, w);
}
bool get(const Frame& f, uint32_t& nonce, CountersReply& m) {
  Reader r = reader(f);
  nonce = r.u32();
  return get_steps(r, m.first, m.count, m.steps) && f.type == Type::counters_reply && r.done();
}

void put(Frame& f, uint32_t nonce, const NakInfo& m) {
  Writer w = writer(f, Type::nak);
  w.u32(nonce);
  w.u8(uint8_t(m.why));
  w.u16(m.expected_seq);
  w.u8(m.refusal);
  w.u16(uint16_t(m.warp));
  finish(f, w);
}
bool get(const Frame& f, uint32_t& nonce, NakInfo& m) {
  Reader r = reader(f);
  nonce = r.u32();
  const uint8_t why = r.u8();
  m.why = Nak(why);
  m.expected_seq = r.u16();
  m.refusal = r.u8();
  m.warp = int16_t(r.u16());
  return f.type == Type::nak && r.done() && why >= 1 && why <= 8;
}

void put_ack(Frame& f, uint32_t nonce) {
  Writer w = writer(f, Type::ack);
  w.u32(nonce);
  finish(f, w);
}
bool get_ack(const Frame& f, uint32_t& nonce) {
  Reader r = reader(f);
  nonce = r.u32();
  return f.type == Type::ack && r.done();
}

bool reply_nonce(const Frame& f, uint32_t& nonce) {
  Reader r = reader(f);
  nonce = r.u32();
  return r.ok;
}

}  // namespace weave::protocol
