// The shared interlocks checked at every pose against every motion, with an independent table of the rules (docs/runtime.md, paper Sec. 3.1-3.3).
#include <catch2/catch.hpp>

#include <functional>
#include <set>
#include <vector>

#include "weave/hal/interlocks.hpp"

using namespace weave::hal;
using namespace weave::hal::interlock;

namespace {

using M = Move<double>;
using K = MotionKind;
using R = Refusal;

/// One rule in the words of the machine: while `when` holds, `motion` must not start.
struct Rule {
  R why;
  std::function<bool(const M&)> motion;
  std::function<bool(const Pose&, const M&)> when;
};

bool changes(const Pose& s, const M& m) {
  switch (m.kind) {
    case K::platform: return s.platform != m.platform;
    case K::reed: return s.reed != m.reed;
    case K::blade: return s.blade_holding != m.flag;
    case K::limiters: return s.limiters_closed != m.flag;
    case K::clamp: return s.clamp_pressing != m.flag;
    default: return true;
  }
}

bool is(const M& m, K k) { return m.kind == k; }
bool thread(const M& m) { return m.kind == K::release || m.kind == K::pull; }

/// The rules as a table, written from the machine's description rather than from check():
/// the order of the rows does not matter (the test accepts any refusal whose rule is broken).
const std::vector<Rule>& rules() {
  static const std::vector<Rule> table{
      // A latched fault blocks everything but reset; an unhomed machine everything but reset and home.
      {R::faulted, [](const M& m) { return !is(m, K::reset); }, [](const Pose& s, const M&) { return s.faulted; }},
      {R::not_homed, [](const M& m) { return !is(m, K::reset) && !is(m, K::home); },
       [](const Pose& s, const M&) { return !s.homed; }},
      // The platform moves only with the blade free, the limiters open and the reed back by the heddles.
      {R::platform_blade_holding, [](const M& m) { return is(m, K::platform); },
       [](const Pose& s, const M& m) { return changes(s, m) && s.blade_holding; }},
      {R::platform_limiters_closed, [](const M& m) { return is(m, K::platform); },
       [](const Pose& s, const M& m) { return changes(s, m) && s.limiters_closed; }},
      {R::platform_reed_away, [](const M& m) { return is(m, K::platform); },
       [](const Pose& s, const M& m) { return changes(s, m) && s.reed != ReedPos::near_heddle; }},
      // Solenoids are set with the platform down, no wider than the machine.
      {R::too_wide, [](const M& m) { return is(m, K::solenoids) || thread(m); },
       [](const Pose& s, const M& m) { return m.width > s.warps; }},
      {R::solenoids_platform_up, [](const M& m) { return is(m, K::solenoids); },
       [](const Pose& s, const M&) { return s.platform != Platform::down; }},
      // Thread is released or pulled only in positive lengths, limiters open, blade free, clamp pressing.
      {R::thread_length_not_positive, thread, [](const Pose&, const M& m) { return !(m.length > 0); }},
      {R::thread_limiters_closed, thread, [](const Pose& s, const M&) { return s.limiters_closed; }},
      {R::thread_blade_holding, thread, [](const Pose& s, const M&) { return s.blade_holding; }},
      {R::thread_clamp_lifted, thread, [](const Pose& s, const M&) { return !s.clamp_pressing; }},
      // While the blade holds, the reed may only go on to the clamp.
      {R::reed_blade_holding, [](const M& m) { return is(m, K::reed); },
       [](const Pose& s, const M& m) { return changes(s, m) && s.blade_holding && m.reed != ReedPos::under_clamp; }},
      // Passing the limiters (leaving or reaching the heddle stop) needs them open.
      {R::reed_limiters_closed, [](const M& m) { return is(m, K::reed); },
       [](const Pose& s, const M& m) {
         const bool leaves = s.reed == ReedPos::near_heddle && m.reed != ReedPos::near_heddle;
         const bool returns = s.reed != ReedPos::near_heddle && m.reed == ReedPos::near_heddle;
         return changes(s, m) && (leaves || returns) && s.limiters_closed;
       }},
      // Beat-up: under the clamp only from the middle, blade holding, clamp lifted.
      {R::reed_clamp_not_from_middle, [](const M& m) { return is(m, K::reed) && m.reed == ReedPos::under_clamp; },
       [](const Pose& s, const M& m) { return changes(s, m) && s.reed != ReedPos::middle; }},
      {R::reed_clamp_blade_released, [](const M& m) { return is(m, K::reed) && m.reed == ReedPos::under_clamp; },
       [](const Pose& s, const M& m) { return changes(s, m) && !s.blade_holding; }},
      {R::reed_clamp_pressing, [](const M& m) { return is(m, K::reed) && m.reed == ReedPos::under_clamp; },
       [](const Pose& s, const M& m) { return changes(s, m) && s.clamp_pressing; }},
      // The blade takes hold at the middle with the limiters closed; it lets go only onto a pressing clamp.
      {R::blade_not_at_middle, [](const M& m) { return is(m, K::blade) && m.flag; },
       [](const Pose& s, const M& m) { return changes(s, m) && s.reed != ReedPos::middle; }},
      {R::blade_limiters_open, [](const M& m) { return is(m, K::blade) && m.flag; },
       [](const Pose& s, const M& m) { return changes(s, m) && !s.limiters_closed; }},
      {R::blade_clamp_lifted, [](const M& m) { return is(m, K::blade) && !m.flag; },
       [](const Pose& s, const M& m) { return changes(s, m) && !s.clamp_pressing; }},
      // The limiters open only when the blade is free; the clamp lifts only while the blade holds.
      {R::limiters_blade_holding, [](const M& m) { return is(m, K::limiters) && !m.flag; },
       [](const Pose& s, const M& m) { return changes(s, m) && s.blade_holding; }},
      {R::clamp_blade_released, [](const M& m) { return is(m, K::clamp) && !m.flag; },
       [](const Pose& s, const M& m) { return changes(s, m) && !s.blade_holding; }},
      // The shuttle crosses to the other side through an open shed, reed back, nothing holding.
      {R::weft_negative, [](const M& m) { return is(m, K::shuttle); }, [](const Pose&, const M& m) { return !(m.length >= 0); }},
      {R::shuttle_same_side, [](const M& m) { return is(m, K::shuttle); },
       [](const Pose& s, const M& m) { return s.shuttle == m.side; }},
      {R::shuttle_no_shed, [](const M& m) { return is(m, K::shuttle); },
       [](const Pose& s, const M&) { return s.platform != Platform::up; }},
      {R::shuttle_reed_away, [](const M& m) { return is(m, K::shuttle); },
       [](const Pose& s, const M&) { return s.reed != ReedPos::near_heddle; }},
      {R::shuttle_limiters_closed, [](const M& m) { return is(m, K::shuttle); },
       [](const Pose& s, const M&) { return s.limiters_closed; }},
      {R::shuttle_blade_holding, [](const M& m) { return is(m, K::shuttle); },
       [](const Pose& s, const M&) { return s.blade_holding; }},
      {R::shuttle_clamp_lifted, [](const M& m) { return is(m, K::shuttle); },
       [](const Pose& s, const M&) { return !s.clamp_pressing; }},
  };
  return table;
}

std::vector<Pose> every_pose() {
  std::vector<Pose> poses;
  for (int bits = 0; bits < (1 << 9); ++bits) {
    Pose p;
    p.warps = 4;
    p.homed = bits & 1;
    p.faulted = bits & 2;
    p.platform = bits & 4 ? Platform::down : Platform::up;
    p.blade_holding = bits & 8;
    p.limiters_closed = bits & 16;
    p.clamp_pressing = bits & 32;
    p.shuttle = bits & 64 ? Side::right : Side::left;
    const int reed = (bits >> 7) & 3;
    if (reed == 3) continue;
    p.reed = static_cast<ReedPos>(reed);
    poses.push_back(p);
  }
  return poses;
}

std::vector<M> every_motion() {
  std::vector<M> moves;
  auto add = [&](M m) { moves.push_back(m); };
  add(M{K::reset});
  for (Side s : {Side::left, Side::right}) add(M{.kind = K::home, .side = s});
  add(M{K::park});
  for (Platform p : {Platform::up, Platform::down}) add(M{.kind = K::platform, .platform = p});
  for (int w : {0, 4, 5}) add(M{.kind = K::solenoids, .width = w});
  for (K k : {K::release, K::pull})
    for (int w : {1, 4, 5})
      for (double len : {2.0, 0.0, -1.0}) add(M{.kind = k, .width = w, .length = len});
  for (int r = 0; r < 3; ++r) add(M{.kind = K::reed, .reed = static_cast<ReedPos>(r)});
  for (K k : {K::blade, K::limiters, K::clamp})
    for (bool f : {false, true}) add(M{.kind = k, .flag = f});
  for (Side s : {Side::left, Side::right})
    for (double len : {30.0, 0.0, -1.0}) add(M{.kind = K::shuttle, .length = len, .side = s});
  return moves;
}

}  // namespace

TEST_CASE("interlocks: every pose and motion against an independent table of the rules", "[hal][interlocks]") {
  const auto poses = every_pose();
  const auto moves = every_motion();
  REQUIRE(poses.size() == 384);
  std::set<R> seen;
  long refused = 0, allowed = 0;
  for (const Pose& s : poses)
    for (const M& m : moves) {
      std::set<R> broken;
      for (const Rule& r : rules())
        if (r.motion(m) && r.when(s, m)) broken.insert(r.why);
      // Pulls never find a short beam here: the pull rule is tested with its counters elsewhere.
      const Verdict v = check(s, m, [](double) { return int32_t{-1}; });
      INFO("pose homed=" << s.homed << " faulted=" << s.faulted << " platform=" << int(s.platform) << " reed="
                         << int(s.reed) << " blade=" << s.blade_holding << " limiters=" << s.limiters_closed
                         << " clamp=" << s.clamp_pressing << " shuttle=" << int(s.shuttle) << "; motion kind="
                         << int(m.kind) << " width=" << m.width << " length=" << m.length << " platform="
                         << int(m.platform) << " reed=" << int(m.reed) << " side=" << int(m.side) << " flag=" << m.flag
                         << "; refusal " << int(v.why));
      if (broken.empty()) {
        CHECK(v.why == R::none);
        ++allowed;
      } else {
        CHECK(broken.count(v.why) == 1);
        ++refused;
        seen.insert(v.why);
      }
    }
  // Every rule of the table decides some case on its own (none is dead), and both verdicts occur.
  CHECK(allowed > 100);
  CHECK(refused > 1000);
  for (const Rule& r : rules()) {
    INFO("rule " << int(r.why));
    CHECK(seen.count(r.why) == 1);
  }
}
