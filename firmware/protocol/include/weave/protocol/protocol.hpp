// The host-MCU wire protocol (docs/protocol.md): frames, CRC-16/CCITT, the streaming parser and the message layouts; freestanding, compiled by the host and the firmware.
//
// Frame: SYNC(0x7E) LEN SEQ_LO SEQ_HI TYPE PAYLOAD[LEN-3] CRC_HI CRC_LO, where LEN counts
// SEQ..PAYLOAD (3..255) and the CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) covers LEN..PAYLOAD.
// Multi-byte payload fields are little-endian. No allocation, no exceptions.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "weave/hal/interlocks.hpp"

namespace weave::protocol {

inline constexpr uint8_t kSync = 0x7E;
inline constexpr uint8_t kVersion = 1;               ///< protocol version, checked in the handshake
inline constexpr size_t kMaxPayload = 252;           ///< LEN <= 255
inline constexpr size_t kMaxFrame = 2 + 3 + kMaxPayload + 2;
inline constexpr int kMaxWarps = 128;                ///< solenoid/shed bitmaps are 16 bytes
inline constexpr int kBitmapBytes = kMaxWarps / 8;
inline constexpr int kCountersPerFrame = 60;         ///< int32 beam counters per COUNTERS reply
inline constexpr int kAdoptPerFrame = 50;            ///< int32 beam counters per ADOPT request

/// Sequence numbers of sequenced frames run 0..0xFFFE and wrap; 0xFFFF marks out-of-band
/// frames (hello, estop, emu_config) and their replies.
inline constexpr uint16_t kOutOfBand = 0xFFFF;
constexpr uint16_t next_seq(uint16_t s) { return s >= 0xFFFE ? 0 : uint16_t(s + 1); }

/// CRC-16/CCITT-FALSE of `n` bytes (check value of "123456789": 0x29B1).
uint16_t crc16(const uint8_t* data, size_t n, uint16_t crc = 0xFFFF);

/// Frame types. Host -> MCU below 0x80, MCU -> host from 0x80.
enum class Type : uint8_t {
  hello = 0x01,      ///< out of band: handshake; answered by hello_reply
  config = 0x02,     ///< sequenced: timing model and watchdog
  motion = 0x03,     ///< sequenced: one motion with its MotionTag; answered by status (accepted) or nak
  status = 0x04,     ///< sequenced: report the machine state (also the heartbeat)
  counters = 0x05,   ///< sequenced: read beam counters
  commit = 0x06,     ///< sequenced: record a MotionTag
  adopt = 0x08,      ///< sequenced: after a reset and home, take over the host's job accounting
  estop = 0x07,      ///< out of band: stop every axis now and latch a fault
  emu_config = 0x20, ///< out of band, emulated boards only: speed factor
  hello_reply = 0x81,
  ack = 0x80,
  nak = 0x82,
  status_reply = 0x84,
  counters_reply = 0x85,
  emu_ack = 0xA0,    ///< reply to emu_config (consumed by the emulator, never seen by the host)
};

/// Why the MCU refused a frame (nak payload byte 0).
enum class Nak : uint8_t {
  bad_crc = 1,         ///< a frame failed its CRC or length check: retransmit
  bad_seq = 2,         ///< neither the next nor the last sequence number
  malformed = 3,       ///< payload of the wrong size or with bad values
  unknown_type = 4,
  not_configured = 5,  ///< no config since boot (e.g. after an MCU reset)
  busy = 6,            ///< a motion is executing
  refused = 7,         ///< the interlocks refused the motion (detail: refusal code, warp)
  faulted = 8,         ///< latched fault: only reset is accepted
};

/// Latched fault causes (status_reply).
enum class FaultKind : uint8_t { none = 0, refusal = 1, watchdog = 2, estop = 3, hardware = 4 };

/// Board identities (hello_reply).
enum class Board : uint8_t { native = 1, qemu = 2, f103 = 3 };
const char* board_name(Board b);

// ---- little-endian field access -------------------------------------------------------

struct Writer {
  uint8_t* p;
  size_t cap;
  size_t n = 0;
  bool ok = true;
  void u8(uint8_t v) {
    if (n + 1 > cap) { ok = false; return; }
    p[n++] = v;
  }
  void u16(uint16_t v) { u8(uint8_t(v)); u8(uint8_t(v >> 8)); }
  void u32(uint32_t v) { u16(uint16_t(v)); u16(uint16_t(v >> 16)); }
  void u64(uint64_t v) { u32(uint32_t(v)); u32(uint32_t(v >> 32)); }
  void i32(int32_t v) { u32(uint32_t(v)); }
  void i64(int64_t v) { u64(uint64_t(v)); }
  void bytes(const uint8_t* b, size_t k) { for (size_t i = 0; i < k; ++i) u8(b[i]); }
};

struct Reader {
  const uint8_t* p;
  size_t size;
  size_t n = 0;
  bool ok = true;
  uint8_t u8() {
    if (n + 1 > size) { ok = false; return 0; }
    return p[n++];
  }
  uint16_t u16() { uint16_t a = u8(); return uint16_t(a | (uint16_t(u8()) << 8)); }
  uint32_t u32() { uint32_t a = u16(); return a | (uint32_t(u16()) << 16); }
  uint64_t u64() { uint64_t a = u32(); return a | (uint64_t(u32()) << 32); }
  int32_t i32() { return int32_t(u32()); }
  int64_t i64() { return int64_t(u64()); }
  void bytes(uint8_t* b, size_t k) { for (size_t i = 0; i < k; ++i) b[i] = u8(); }
  bool done() const { return ok && n == size; }
};

// ---- frames -----------------------------------------------------------------------------

struct Frame {
  uint16_t seq = 0;
  Type type = Type::hello;
  uint8_t len = 0;  ///< payload bytes
  uint8_t payload[kMaxPayload] = {};
};

/// Encodes `f` into `out` (at least kMaxFrame bytes); returns the frame's size.
size_t encode(const Frame& f, uint8_t* out);

/// A streaming frame parser: feed it bytes one at a time; it resynchronises on the next
/// SYNC after any garbage, bad length or bad CRC (re-scanning the bytes it had buffered).
class Parser {
public:
  enum class Result : uint8_t { none, frame, error };
  /// Feeds one byte. Returns `frame` when a valid frame is complete (read it with frame()),
  /// `error` when buffered bytes were discarded as a bad frame (counted in errors()).
  Result feed(uint8_t byte);
  /// After a resynchronisation several frames may be buffered: call until it returns none.
  Result more() { return n_ ? scan() : Result::none; }
  const Frame& frame() const { return frame_; }
  uint32_t errors() const { return errors_; }
  uint32_t frames() const { return frames_; }
  void reset() { n_ = 0; }

private:
  Result scan();
  uint8_t buf_[kMaxFrame] = {};
  size_t n_ = 0;
  Frame frame_;
  uint32_t errors_ = 0;
  uint32_t frames_ = 0;
};

// ---- messages ---------------------------------------------------------------------------

struct Tag {
  int32_t stmt = -1;
  int16_t motion = -1;
};

struct Hello {
  uint8_t protocol = kVersion;
};

struct HelloReply {
  uint8_t protocol = kVersion;
  uint8_t fw_major = 0, fw_minor = 0, fw_patch = 0;
  Board board = Board::native;
  uint16_t warps = 0;
  uint32_t steps_per_mm = 0;  ///< beam counters are in steps; weft is in micrometres
  uint32_t boot_nonce = 0;
  uint16_t last_seq = 0;      ///< the last sequenced frame executed (the host continues at +1)
  bool configured = false;
};

/// Timing model (microseconds) and watchdog.
struct Config {
  uint32_t times_us[12] = {};   ///< reset, home, park, platform, solenoids, reed_to_middle, reed_under_clamp,
                                ///< reed_back, blade, limiters, clamp, shuttle_travel
  uint32_t beam_us_per_mm = 0;
  uint16_t watchdog_ms = 0;     ///< 0 = off
};

struct MotionCmd {
  Tag tag;
  uint8_t kind = 0;             ///< hal::MotionKind
  uint8_t arg = 0;              ///< platform / reed / side / flag, by kind
  int32_t length = 0;           ///< beams: steps; shuttle: weft micrometres
  uint16_t width = 0;           ///< entries of the selection
  uint8_t bits[kBitmapBytes] = {};
};

struct Status {
  uint32_t boot_nonce = 0;
  hal::interlock::Pose pose;    ///< warps, homed, faulted, platform, reed, blade, limiters, clamp, shuttle
  bool busy = false, configured = false;
  FaultKind fault = FaultKind::none;
  uint8_t fault_refusal = 0;    ///< interlock::Refusal when fault == refusal
  uint8_t fault_motion = 0;     ///< the motion kind that faulted
  int16_t fault_warp = -1;
  Tag last;                     ///< the last committed tag
  uint32_t motions = 0;
  uint64_t clock_us = 0;
  int64_t weft_um = 0;
  uint32_t travels = 0, beatups = 0;
  uint32_t counters_gen = 0;    ///< bumped whenever a beam counter changes
  uint8_t solenoids[kBitmapBytes] = {};
  uint8_t lifted[kBitmapBytes] = {};
};

struct CountersReq {
  uint16_t first = 0;
  uint8_t count = 0;
};

struct CountersReply {
  uint16_t first = 0;
  uint8_t count = 0;
  int32_t steps[kCountersPerFrame] = {};
};

/// After an MCU reset and a new home, the job's accounting as the host recorded it: the
/// counters, clock and last tag are set (not a motion); beams first..first+count-1 get
/// `steps`. Sent in chunks of kAdoptPerFrame beams, each carrying the same totals.
struct Adopt {
  Tag last;
  uint32_t motions = 0;
  uint64_t clock_us = 0;
  int64_t weft_um = 0;
  uint32_t travels = 0, beatups = 0;
  uint16_t first = 0;
  uint8_t count = 0;
  int32_t steps[kAdoptPerFrame] = {};
};

struct NakInfo {
  Nak why = Nak::bad_crc;
  uint16_t expected_seq = 0;
  uint8_t refusal = 0;
  int16_t warp = -1;
};

// Every MCU -> host frame payload starts with the boot nonce (u32), so that a reset is seen
// on the very next reply. The encoders below write it; the decoders return it.
void put(Frame& f, const Hello& m);
void put(Frame& f, const HelloReply& m);
void put(Frame& f, const Config& m);
void put(Frame& f, const MotionCmd& m);
void put(Frame& f, const Status& m);
void put(Frame& f, const Tag& m);
void put(Frame& f, const CountersReq& m);
void put(Frame& f, const Adopt& m);
void put(Frame& f, uint32_t nonce, const CountersReply& m);
void put(Frame& f, uint32_t nonce, const NakInfo& m);
void put_ack(Frame& f, uint32_t nonce);

bool get(const Frame& f, Hello& m);
bool get(const Frame& f, HelloReply& m);
bool get(const Frame& f, Config& m);
bool get(const Frame& f, MotionCmd& m);
bool get(const Frame& f, Status& m);
bool get(const Frame& f, Tag& m);
bool get(const Frame& f, CountersReq& m);
bool get(const Frame& f, Adopt& m);
bool get(const Frame& f, uint32_t& nonce, CountersReply& m);
bool get(const Frame& f, uint32_t& nonce, NakInfo& m);
bool get_ack(const Frame& f, uint32_t& nonce);

/// The boot nonce at the head of any MCU -> host payload (false if too short).
bool reply_nonce(const Frame& f, uint32_t& nonce);

inline bool bit(const uint8_t* bits, int i) { return (bits[i >> 3] >> (i & 7)) & 1; }
inline void set_bit(uint8_t* bits, int i, bool v) {
  if (v) bits[i >> 3] = uint8_t(bits[i >> 3] | (1u << (i & 7)));
  else bits[i >> 3] = uint8_t(bits[i >> 3] & ~(1u << (i & 7)));
}

}  // namespace weave::protocol
