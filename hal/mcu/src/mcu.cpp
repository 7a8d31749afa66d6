// The MCU backend: handshake, sequenced request/response with retransmission, motions polled to completion, state mirrored from the MCU's reports.
#include "weave/hal/mcu.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <fmt/core.h>

#include "weave/hal/fault.hpp"
#include "weave/hal/motion_views.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/protocol/protocol.hpp"

namespace weave::hal {

namespace proto = weave::protocol;
using Clock = std::chrono::steady_clock;

struct McuMachine::Reply {
  proto::Frame frame;
};

// The capability interfaces are thin views that turn each call into a Motion for run().
struct McuMachine::Views : MotionViews<McuMachine> {
  StateSensors<McuMachine> sensors;
  explicit Views(McuMachine& s) : MotionViews<McuMachine>(s), sensors(s) {}
};

McuMachine::McuMachine(Profile profile, const std::string& device, int baud, int watchdog_ms)
    : profile_(std::move(profile)), link_(std::make_unique<McuLink>(device, baud)), watchdog_ms_(watchdog_ms),
      views_(std::make_unique<Views>(*this)) {
  proto::Frame e;
  e.seq = proto::kOutOfBand;
  e.type = proto::Type::estop;
  e.len = 0;
  estop_frame_n_ = proto::encode(e, estop_frame_);
  try {
    handshake();
  } catch (const Fault& f) {
    throw diag::UserError(fmt::format("the MCU at {} did not complete the handshake: {}", device, f.what()));
  }
}

McuMachine::~McuMachine() = default;

Jacquard& McuMachine::jacquard() { return views_->jacquard; }
WarpBeams& McuMachine::beams() { return views_->beams; }
Reed& McuMachine::reed() { return views_->reed; }
Limiters& McuMachine::limiters() { return views_->limiters; }
Clamp& McuMachine::clamp() { return views_->clamp; }
Shuttle& McuMachine::shuttle() { return views_->shuttle; }
const Sensors& McuMachine::sensors() const { return views_->sensors; }

void McuMachine::fail(const std::string& why) {
  if (host_fault_.empty()) host_fault_ = why;
  state_.faulted = true;
  state_.fault = host_fault_;
  throw Fault(why);
}

McuMachine::Reply McuMachine::transact(std::uint8_t type, const std::uint8_t* payload, std::size_t n, bool sequenced) {
  proto::Frame req;
  req.type = proto::Type(type);
  req.len = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) req.payload[i] = payload[i];
  req.seq = sequenced ? next_seq_ : proto::kOutOfBand;
  if (sequenced) next_seq_ = proto::next_seq(next_seq_);
  std::uint8_t out[proto::kMaxFrame];
  const std::size_t len = proto::encode(req, out);
  proto::Parser parser;
  const auto give_up = Clock::now() + std::chrono::seconds(5);
  // Retransmission timeout from the measured round trip (a serial line at 115200 baud is
  // ~20 ms, the emulator well under 1 ms), doubling on every retry.
  int timeout_ms = std::clamp(static_cast<int>(3 * srtt_ms_) + 3, 5, 400);
  const auto t0 = Clock::now();
  for (int attempt = 0;; ++attempt) {
    if (Clock::now() > give_up)
      fail(fmt::format("the MCU at {} does not answer ({} transmissions of one frame in 5 s)", link_->device(),
                       attempt));
    link_->write(out, len);
    ++stats_.frames_sent;
    if (attempt > 0) ++stats_.retransmissions;
    const auto until = Clock::now() + std::chrono::milliseconds(timeout_ms);
    bool again = false;
    while (!again) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      if (left <= 0) break;
      std::uint8_t buf[512];
      const std::size_t got = link_->read(buf, sizeof buf, static_cast<int>(left));
      for (std::size_t i = 0; i < got; ++i) {
        auto r = parser.feed(buf[i]);
        while (r != proto::Parser::Result::none) {
          if (r == proto::Parser::Result::error) {
            // A damaged reply (ours, most likely): ask again at once.
            ++stats_.bad_frames_received;
            again = true;
          } else {
            const proto::Frame& f = parser.frame();
            proto::NakInfo nak;
            std::uint32_t nonce = 0;
            if (f.type == proto::Type::nak && proto::get(f, nonce, nak) && nak.why == proto::Nak::bad_crc) {
              ++stats_.naks;
              again = true;  // the MCU saw a damaged frame: retransmit now
            } else if (f.seq == req.seq) {
              if (attempt == 0)
                srtt_ms_ = 0.875 * srtt_ms_ +
                           0.125 * std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
              Reply reply{f};
              if (nonce_ != 0 && type != static_cast<std::uint8_t>(proto::Type::hello) && proto::reply_nonce(f, nonce) &&
                  nonce != nonce_) {
                reset_seen_ = true;
                fail(fmt::format("the MCU was reset (boot nonce {:08x}, was {:08x}): it lost the machine's position "
                                 "and its thread counts",
                                 nonce, nonce_));
              }
              return reply;
            }
            // Anything else is a stale duplicate of an earlier reply: ignore it.
          }
          r = parser.more();
        }
      }
    }
    timeout_ms = std::min(timeout_ms * 2, 400);
  }
}

void McuMachine::handshake() {
  const std::uint8_t hello[1] = {proto::kVersion};
  Reply r = transact(static_cast<std::uint8_t>(proto::Type::hello), hello, 1, false);
  proto::HelloReply h;
  if (!proto::get(r.frame, h)) fail("malformed handshake reply");
  if (h.protocol != proto::kVersion)
    throw diag::UserError(fmt::format("the MCU at {} speaks protocol {}, this weave speaks {}: update its firmware",
                                      link_->device(), h.protocol, proto::kVersion));
  if (h.warps < profile_.warps)
    throw diag::UserError(fmt::format("the MCU at {} drives {} warps, the machine `{}` needs {}", link_->device(),
                                      h.warps, profile_.name, profile_.warps));
  nonce_ = h.boot_nonce;
  steps_per_mm_ = h.steps_per_mm ? h.steps_per_mm : 1;
  next_seq_ = proto::next_seq(h.last_seq);
  profile_.warps = h.warps;
  identity_ = fmt::format("{} board, firmware {}.{}.{}, protocol {}, {} warps, {} steps/mm", proto::board_name(h.board),
                          h.fw_major, h.fw_minor, h.fw_patch, h.protocol, h.warps, h.steps_per_mm);
  state_ = MachineState::power_up(h.warps);
  counters_known_ = false;
  // The timing model is the host's profile: the MCU's clock then counts the same seconds.
  proto::Config c;
  const interlock::Times<double> t = times_s(profile_);
  const double v[12] = {t.reset, t.home, t.park, t.platform, t.solenoids, t.reed_to_middle, t.reed_under_clamp,
                        t.reed_back, t.blade, t.limiters, t.clamp, t.shuttle_travel};
  for (int i = 0; i < 12; ++i) c.times_us[i] = static_cast<std::uint32_t>(std::llround(v[i] * 1e6));
  c.beam_us_per_mm = static_cast<std::uint32_t>(std::llround(profile_.timings.beam_s_per_mm * 1e6));
  c.watchdog_ms = static_cast<std::uint16_t>(watchdog_ms_);
  proto::Frame cf;
  proto::put(cf, c);
  // A motion left running by a host that died: wait for it to end before configuring.
  for (;;) {
    refresh();
    if (!state_busy_) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Reply cr = transact(static_cast<std::uint8_t>(proto::Type::config), cf.payload, cf.len, true);
  std::uint32_t nonce = 0;
  if (!proto::get_ack(cr.frame, nonce)) fail("the MCU refused the timing configuration");
  configured_ = true;
  refresh();
}

MachineState McuMachine::state() const {
  if (host_fault_.empty() && Clock::now() - reported_at_ > std::chrono::milliseconds(200)) {
    try {
      const_cast<McuMachine*>(this)->refresh();  // the object itself is never const
    } catch (const Fault&) {
      // fail() latched the cause into state_.
    }
  }
  return state_;
}

void McuMachine::absorb_status(const void* status) {
  const auto& s = *static_cast<const proto::Status*>(status);
  reported_at_ = Clock::now();
  state_busy_ = s.busy;
  MachineState& m = state_;
  set_pose(m, s.pose);
  m.faulted = s.pose.faulted || !host_fault_.empty();
  const auto n = static_cast<std::size_t>(s.pose.warps);
  m.solenoids.assign(n, 0);
  m.lifted.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    m.solenoids[i] = proto::bit(s.solenoids, static_cast<int>(i)) ? 1 : 0;
    m.lifted[i] = proto::bit(s.lifted, static_cast<int>(i)) ? 1 : 0;
  }
  m.weft_mm = static_cast<double>(s.weft_um) / 1000.0;
  m.travels = static_cast<int>(s.travels);
  m.beatups = static_cast<int>(s.beatups);
  m.clock_s = static_cast<double>(s.clock_us) / 1e6;
  m.motions = s.motions;
  m.last = MotionTag{s.last.stmt, s.last.motion};
  fault_kind_ = static_cast<int>(s.fault);
  fault_refusal_ = s.fault_refusal;
  fault_motion_ = s.fault_motion;
  fault_warp_ = s.fault_warp;
  m.fault = m.faulted ? fault_text() : std::string();
  if (!counters_known_ || s.counters_gen != counters_gen_) {
    counters_gen_ = s.counters_gen;
    read_counters();
  }
}

void McuMachine::read_counters() {
  const int n = state_.warps;
  state_.paid_out_mm.assign(static_cast<std::size_t>(n), 0.0);
  for (int first = 0; first < n; first += proto::kCountersPerFrame) {
    proto::Frame q;
    proto::put(q, proto::CountersReq{static_cast<std::uint16_t>(first),
                                     static_cast<std::uint8_t>(std::min(proto::kCountersPerFrame, n - first))});
    Reply r = transact(static_cast<std::uint8_t>(proto::Type::counters), q.payload, q.len, true);
    proto::CountersReply c;
    std::uint32_t nonce = 0;
    if (!proto::get(r.frame, nonce, c) || c.first != first) fail("malformed counters reply from the MCU");
    for (int i = 0; i < c.count; ++i)
      state_.paid_out_mm[static_cast<std::size_t>(first + i)] = static_cast<double>(c.steps[i]) / steps_per_mm_;
  }
  counters_known_ = true;
}

void McuMachine::refresh() {
  Reply r = transact(static_cast<std::uint8_t>(proto::Type::status), nullptr, 0, true);
  proto::Status s;
  if (!proto::get(r.frame, s)) fail("malformed status reply from the MCU");
  if (configured_ && !s.configured) {
    reset_seen_ = true;
    fail(fmt::format("the MCU was reset (it lost its configuration, boot nonce {:08x}): it lost the machine's "
                     "position and its thread counts",
                     s.boot_nonce));
  }
  absorb_status(&s);
}

std::string McuMachine::fault_text() const {
  if (!host_fault_.empty()) return host_fault_;
  const auto motion_name = [&]() -> std::string {
    if (fault_motion_ < kMotionKinds && static_cast<int>(last_motion_.kind) == fault_motion_) return describe(last_motion_);
    if (fault_motion_ < kMotionKinds) return fmt::format("motion kind {}", fault_motion_);
    return "no motion";
  };
  switch (static_cast<proto::FaultKind>(fault_kind_)) {
    case proto::FaultKind::none: return "";
    case proto::FaultKind::refusal:
      if (static_cast<int>(last_motion_.kind) == fault_motion_)
        return fmt::format("the MCU refused `{}`: {}", describe(last_motion_),
                           refusal_text(before_last_, last_motion_, static_cast<interlock::Refusal>(fault_refusal_),
                                        fault_warp_));
      return fmt::format("the MCU refused a motion (interlock {})", fault_refusal_);
    case proto::FaultKind::watchdog:
      return fmt::format("the MCU's watchdog stopped every axis during `{}`: the host was silent for more than {} ms",
                         motion_name(), watchdog_ms_);
    case proto::FaultKind::estop: return "emergency stop";
    case proto::FaultKind::hardware: return "the MCU reports a hardware fault";
  }
  return "unknown MCU fault";
}

bool McuMachine::faulted() const { return state_.faulted || estop_requested_.load(); }

void McuMachine::estop() noexcept {
  // Signal-safe: one write of a prepared frame; the MCU acts on it out of sequence.
  estop_requested_.store(true);
  link_->write_now(estop_frame_, estop_frame_n_);
}

void McuMachine::confirm_estop() {
  // The frame itself may be lost on the wire: send it until the MCU reports the fault.
  for (int attempt = 0; attempt < 20 && !state_.faulted; ++attempt) {
    link_->write(estop_frame_, estop_frame_n_);
    refresh();
  }
  if (!state_.faulted) fail("the MCU did not confirm the emergency stop: cut the machine's power");
  estop_requested_.store(false);
}

void McuMachine::run(const Motion& m) {
  if (estop_requested_.load()) confirm_estop();
  if (!host_fault_.empty() && m.kind != Motion::Kind::reset) throw Fault(host_fault_);
  proto::MotionCmd c;
  c.tag = proto::Tag{static_cast<std::int32_t>(next_tag_.stmt), static_cast<std::int16_t>(next_tag_.motion)};
  next_tag_ = MotionTag{};
  c.kind = static_cast<std::uint8_t>(m.kind);
  switch (m.kind) {
    case Motion::Kind::home:
    case Motion::Kind::shuttle: c.arg = static_cast<std::uint8_t>(m.side); break;
    case Motion::Kind::platform: c.arg = static_cast<std::uint8_t>(m.platform); break;
    case Motion::Kind::reed: c.arg = static_cast<std::uint8_t>(m.reed); break;
    case Motion::Kind::blade:
    case Motion::Kind::limiters:
    case Motion::Kind::clamp: c.arg = m.flag ? 1 : 0; break;
    default: c.arg = 0;
  }
  if (m.bits.size() > static_cast<std::size_t>(proto::kMaxWarps))
    throw Fault(fmt::format("machine refused `{}`: selection of {} warps is wider than the machine's {} warps",
                            describe(m), m.bits.size(), state_.warps));
  c.width = static_cast<std::uint16_t>(m.bits.size());
  for (std::size_t i = 0; i < m.bits.size(); ++i) proto::set_bit(c.bits, static_cast<int>(i), m.bits[i] != 0);
  if (m.kind == Motion::Kind::release || m.kind == Motion::Kind::pull || m.kind == Motion::Kind::shuttle) {
    // Beams count steps, the shuttle counts micrometres of weft: the length must be whole.
    const double per_mm = m.kind == Motion::Kind::shuttle ? 1000.0 : static_cast<double>(steps_per_mm_);
    const double units = m.mm * per_mm;
    if (!std::isfinite(units) || std::fabs(units) > 2e9 || std::fabs(units - std::round(units)) > 1e-6)
      throw Fault(fmt::format("machine refused `{}`: {:g} mm is not a whole number of the MCU's {} ({:g}/mm)",
                              describe(m), m.mm, m.kind == Motion::Kind::shuttle ? "weft micrometres" : "beam steps",
                              per_mm));
    c.length = static_cast<std::int32_t>(std::llround(units));
  }
  proto::Frame f;
  proto::put(f, c);
  before_last_ = state_;
  last_motion_ = m;
  Reply r = transact(static_cast<std::uint8_t>(proto::Type::motion), f.payload, f.len, true);
  proto::Status s;
  if (r.frame.type == proto::Type::nak) {
    proto::NakInfo nak;
    std::uint32_t nonce = 0;
    proto::get(r.frame, nonce, nak);
    refresh();
    if (nak.why == proto::Nak::refused)
      throw Fault(fmt::format("machine refused `{}`: {}", describe(m),
                              refusal_text(before_last_, m, static_cast<interlock::Refusal>(nak.refusal), nak.warp)));
    throw Fault(fmt::format("the MCU refused `{}` (nak {}){}", describe(m), static_cast<int>(nak.why),
                            state_.faulted ? ": " + state_.fault : std::string()));
  }
  if (!proto::get(r.frame, s)) fail(fmt::format("malformed reply from the MCU to `{}`", describe(m)));
  absorb_status(&s);
  // Poll until the MCU reports the motion finished; the polls are its watchdog's heartbeat.
  const int poll_ms = std::max(1, std::min(20, watchdog_ms_ / 4));
  while (state_busy_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
    if (estop_requested_.load()) {
      confirm_estop();
      throw Fault(fmt::format("emergency stop during `{}`", describe(m)));
    }
    refresh();
  }
  if (state_.faulted) throw Fault(state_.fault);
}

void McuMachine::reset() {
  if (!host_fault_.empty()) {
    // After an MCU reset or a broken link: start a new session with the MCU.
    host_fault_.clear();
    nonce_ = 0;
    configured_ = false;
    handshake();
  }
  estop_requested_.store(false);
  run(Motion::make_reset());
}

void McuMachine::home(Side shuttle_side) { run(Motion::make_home(shuttle_side)); }

void McuMachine::park() { run(Motion::make_park()); }

std::string McuMachine::boot_id() const { return fmt::format("{:08x}", nonce_); }

void McuMachine::adopt_counts(const MachineState& counts) {
  if (!host_fault_.empty()) throw Fault(host_fault_);
  // The counters are integers on the MCU: the host's record must be whole units of them.
  auto units = [](double v, double per, const char* what) {
    const double u = v * per;
    if (!std::isfinite(u) || u < 0 || u > 9e15 || std::fabs(u - std::round(u)) > 1e-6 * std::max(1.0, std::fabs(u)))
      throw diag::UserError(fmt::format("cannot give the MCU {} {:g}: not a whole number of its units", what, v));
    return std::llround(u);
  };
  proto::Adopt a;
  a.last = proto::Tag{static_cast<std::int32_t>(counts.last.stmt), static_cast<std::int16_t>(counts.last.motion)};
  a.motions = static_cast<std::uint32_t>(counts.motions);
  a.clock_us = static_cast<std::uint64_t>(std::llround(std::max(0.0, counts.clock_s) * 1e6));
  a.weft_um = units(counts.weft_mm, 1000.0, "a weft length of mm");
  a.travels = static_cast<std::uint32_t>(std::max(0, counts.travels));
  a.beatups = static_cast<std::uint32_t>(std::max(0, counts.beatups));
  const int n = state_.warps;
  for (int first = 0; first < n; first += proto::kAdoptPerFrame) {
    a.first = static_cast<std::uint16_t>(first);
    a.count = static_cast<std::uint8_t>(std::min(proto::kAdoptPerFrame, n - first));
    for (int i = 0; i < a.count; ++i) {
      const auto w = static_cast<std::size_t>(first + i);
      const double mm = w < counts.paid_out_mm.size() ? counts.paid_out_mm[w] : 0.0;
      a.steps[i] = static_cast<std::int32_t>(units(mm, static_cast<double>(steps_per_mm_), "a paid-out length of mm"));
    }
    proto::Frame f;
    proto::put(f, a);
    Reply r = transact(static_cast<std::uint8_t>(proto::Type::adopt), f.payload, f.len, true);
    std::uint32_t nonce = 0;
    if (!proto::get_ack(r.frame, nonce))
      fail("the MCU did not take over the job's counts (its firmware may predate protocol message `adopt`: update it)");
  }
  counters_known_ = false;
  refresh();
}

void McuMachine::commit(const MotionTag& tag) {
  // The motion carried its tag, so the MCU normally has it already; otherwise record it.
  if (state_.last == tag) return;
  proto::Frame f;
  proto::put(f, proto::Tag{static_cast<std::int32_t>(tag.stmt), static_cast<std::int16_t>(tag.motion)});
  Reply r = transact(static_cast<std::uint8_t>(proto::Type::commit), f.payload, f.len, true);
  std::uint32_t nonce = 0;
  if (!proto::get_ack(r.frame, nonce)) fail("the MCU did not record the motion tag");
  state_.last = tag;
}

}  // namespace weave::hal
