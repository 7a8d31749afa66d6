// Every interlock rule (interlocks.hpp) refuses its motion, on the host and on the simulator, and the state one fix away is accepted.
#include <catch2/catch.hpp>

#include <functional>
#include <set>

#include "weave/hal/fault.hpp"
#include "weave/hal/motion.hpp"
#include "weave/hal/profile.hpp"
#include "weave/hal/sim.hpp"

using namespace weave::hal;
using R = interlock::Refusal;

namespace {

MachineState after(MachineState s, std::initializer_list<Motion> ms) {
  for (const Motion& m : ms) {
    REQUIRE_FALSE(refusal(s, m));
    s = apply(std::move(s), m);
  }
  return s;
}

// The states the table starts from, each reached by allowed motions where the machine can get there.
const MachineState kRest = apply(MachineState::power_up(4), Motion::make_home(Side::left));
MachineState rest() { return kRest; }
MachineState down() { return after(rest(), {Motion::make_platform(Platform::down)}); }
MachineState middle() { return after(rest(), {Motion::make_reed(ReedPos::middle)}); }
MachineState closed_at_rest() { return after(rest(), {Motion::make_limiters(true)}); }
MachineState closed_at_middle() { return after(middle(), {Motion::make_limiters(true)}); }
MachineState holding() { return after(closed_at_middle(), {Motion::make_blade(true)}); }
MachineState clamp_lifted() { return after(holding(), {Motion::make_clamp(false)}); }
MachineState paid_2mm() { return after(rest(), {Motion::make_release({1, 1, 0, 0}, 2)}); }
MachineState with(MachineState s, const std::function<void(MachineState&)>& f) {
  f(s);
  return s;
}

struct Case {
  const char* rule;
  R why;
  int warp;                // the short beam of a pull, else -1
  MachineState from;
  Motion motion;
  MachineState fixed_from;  // the same motion is allowed from here (one condition changed)...
  Motion fixed_motion;      // ...or this motion, one parameter changed, from `from`
};

std::vector<Case> cases() {
  const WarpBits all{1, 1, 1, 1};
  const WarpBits two{1, 1, 0, 0};
  const auto right = Motion::make_shuttle(Side::right, 8);
  const auto pdown = Motion::make_platform(Platform::down);
  return {
      {"faulted", R::faulted, -1, with(rest(), [](auto& s) { s.faulted = true; }), Motion::make_clamp(true), rest(), Motion::make_clamp(true)},
      {"faulted: even home", R::faulted, -1, with(rest(), [](auto& s) { s.faulted = true; }), Motion::make_home(Side::left),
       with(rest(), [](auto& s) { s.faulted = true; }), Motion::make_reset()},
      {"not homed", R::not_homed, -1, MachineState::power_up(4), pdown, rest(), pdown},
      {"platform: blade holding", R::platform_blade_holding, -1, with(rest(), [](auto& s) { s.blade_holding = true; }), pdown, rest(), pdown},
      {"platform: limiters closed", R::platform_limiters_closed, -1, closed_at_rest(), pdown, rest(), pdown},
      {"platform: reed away", R::platform_reed_away, -1, middle(), pdown, rest(), pdown},
      {"solenoids: too wide", R::too_wide, -1, down(), Motion::make_solenoids({1, 0, 1, 0, 1}), down(), Motion::make_solenoids({1, 0, 1, 0})},
      {"release: too wide", R::too_wide, -1, rest(), Motion::make_release({1, 0, 1, 0, 1}, 2), rest(), Motion::make_release({1, 0, 1, 0}, 2)},
      {"solenoids: platform up", R::solenoids_platform_up, -1, rest(), Motion::make_solenoids(all), down(), Motion::make_solenoids(all)},
      {"release: length 0", R::thread_length_not_positive, -1, rest(), Motion::make_release(two, 0), rest(), Motion::make_release(two, 0.001)},
      {"pull: length negative", R::thread_length_not_positive, -1, paid_2mm(), Motion::make_pull(two, -1), paid_2mm(), Motion::make_pull(two, 1)},
      {"release: limiters closed", R::thread_limiters_closed, -1, closed_at_rest(), Motion::make_release(two, 2), rest(), Motion::make_release(two, 2)},
      {"pull: limiters closed", R::thread_limiters_closed, -1, with(paid_2mm(), [](auto& s) { s.limiters_closed = true; }),
       Motion::make_pull(two, 2), paid_2mm(), Motion::make_pull(two, 2)},
      {"release: blade holding", R::thread_blade_holding, -1, with(rest(), [](auto& s) { s.blade_holding = true; }),
       Motion::make_release(two, 2), rest(), Motion::make_release(two, 2)},
      {"pull: blade holding", R::thread_blade_holding, -1, with(paid_2mm(), [](auto& s) { s.blade_holding = true; }),
       Motion::make_pull(two, 2), paid_2mm(), Motion::make_pull(two, 2)},
      {"release: clamp lifted", R::thread_clamp_lifted, -1, with(rest(), [](auto& s) { s.clamp_pressing = false; }),
       Motion::make_release(two, 2), rest(), Motion::make_release(two, 2)},
      {"pull: clamp lifted", R::thread_clamp_lifted, -1, with(paid_2mm(), [](auto& s) { s.clamp_pressing = false; }),
       Motion::make_pull(two, 2), paid_2mm(), Motion::make_pull(two, 2)},
      // The boundary: pulling exactly what was paid out is allowed, a hair more is not.
      {"pull: more than paid out", R::pull_more_than_paid_out, 1, with(paid_2mm(), [](auto& s) { s.paid_out_mm[1] = 1.5; }),
       Motion::make_pull(two, 2), paid_2mm(), Motion::make_pull(two, 2)},
      {"pull: a hair more than paid out", R::pull_more_than_paid_out, 0, paid_2mm(), Motion::make_pull(two, 2.000001), paid_2mm(),
       Motion::make_pull(two, 2)},
      {"pull: a beam never paid out", R::pull_more_than_paid_out, 2, paid_2mm(), Motion::make_pull({0, 1, 1, 0}, 1), paid_2mm(),
       Motion::make_pull({0, 1, 0, 0}, 1)},
      {"reed: blade holding", R::reed_blade_holding, -1, holding(), Motion::make_reed(ReedPos::near_heddle), closed_at_middle(),
       Motion::make_reed(ReedPos::middle)},
      {"reed: limiters closed (going out)", R::reed_limiters_closed, -1, closed_at_rest(), Motion::make_reed(ReedPos::middle), rest(),
       Motion::make_reed(ReedPos::middle)},
      {"reed: limiters closed (coming back)", R::reed_limiters_closed, -1, closed_at_middle(), Motion::make_reed(ReedPos::near_heddle),
       middle(), Motion::make_reed(ReedPos::near_heddle)},
      {"reed: under the clamp not from the middle", R::reed_clamp_not_from_middle, -1,
       with(rest(), [](auto& s) { s.blade_holding = true, s.clamp_pressing = false; }), Motion::make_reed(ReedPos::under_clamp),
       clamp_lifted(), Motion::make_reed(ReedPos::under_clamp)},
      {"reed: under the clamp with the blade released", R::reed_clamp_blade_released, -1,
       with(closed_at_middle(), [](auto& s) { s.clamp_pressing = false; }), Motion::make_reed(ReedPos::under_clamp), clamp_lifted(),
       Motion::make_reed(ReedPos::under_clamp)},
      {"reed: under the pressing clamp", R::reed_clamp_pressing, -1, holding(), Motion::make_reed(ReedPos::under_clamp), clamp_lifted(),
       Motion::make_reed(ReedPos::under_clamp)},
      {"blade: not at the middle", R::blade_not_at_middle, -1, closed_at_rest(), Motion::make_blade(true), closed_at_middle(),
       Motion::make_blade(true)},
      {"blade: limiters open", R::blade_limiters_open, -1, middle(), Motion::make_blade(true), closed_at_middle(), Motion::make_blade(true)},
      {"blade: released under a lifted clamp", R::blade_clamp_lifted, -1, clamp_lifted(), Motion::make_blade(false), holding(),
       Motion::make_blade(false)},
      {"limiters: open while the blade holds", R::limiters_blade_holding, -1, holding(), Motion::make_limiters(false), closed_at_middle(),
       Motion::make_limiters(false)},
      {"clamp: lifted without the blade", R::clamp_blade_released, -1, closed_at_middle(), Motion::make_clamp(false), holding(),
       Motion::make_clamp(false)},
      {"shuttle: negative weft", R::weft_negative, -1, rest(), Motion::make_shuttle(Side::right, -1), rest(), Motion::make_shuttle(Side::right, 0)},
      {"shuttle: same side", R::shuttle_same_side, -1, rest(), Motion::make_shuttle(Side::left, 8), rest(), right},
      {"shuttle: no shed", R::shuttle_no_shed, -1, down(), right, rest(), right},
      {"shuttle: reed away", R::shuttle_reed_away, -1, middle(), right, rest(), right},
      {"shuttle: limiters closed", R::shuttle_limiters_closed, -1, closed_at_rest(), right, rest(), right},
      {"shuttle: blade holding", R::shuttle_blade_holding, -1, with(rest(), [](auto& s) { s.blade_holding = true; }), right, rest(), right},
      {"shuttle: clamp lifted", R::shuttle_clamp_lifted, -1, with(rest(), [](auto& s) { s.clamp_pressing = false; }), right, rest(), right},
  };
}

}  // namespace

TEST_CASE("refusals: every interlock rule refuses its motion with its own message, and one fix away it is allowed",
          "[hal][interlocks][refusals]") {
  std::set<R> covered;
  for (const Case& c : cases()) {
    INFO(c.rule << ": `" << describe(c.motion) << "`");
    const auto got = refusal(c.from, c.motion);
    REQUIRE(got);
    CHECK(*got == refusal_text(c.from, c.motion, c.why, c.warp));
    const auto fixed = refusal(c.fixed_from, c.fixed_motion);
    CHECK_FALSE(fixed);
    if (fixed) FAIL_CHECK("the fixed case is refused: " << *fixed);
    covered.insert(c.why);
  }
  // Every rule of interlocks.hpp is in the table.
  for (int i = 1; i < interlock::kRefusals; ++i) {
    INFO("refusal code " << i);
    CHECK(covered.count(static_cast<R>(i)) == 1);
  }
}

TEST_CASE("refusals: the simulator refuses each of them machine-side, latches a fault and keeps its state",
          "[hal][interlocks][refusals][sim]") {
  Profile p = Profile::prototype();
  p.warps = 4;
  for (const Case& c : cases()) {
    INFO(c.rule);
    SimMachine m(p);
    m.restore(c.from);
    const MachineState before = m.state();
    CHECK_THROWS_AS(perform(m, c.motion), Fault);
    CHECK(m.faulted());
    MachineState s = m.state();
    // A machine already faulted keeps its first fault; any other refusal is latched with its rule's text.
    if (c.why != R::faulted) CHECK(s.fault.find(refusal_text(c.from, c.motion, c.why, c.warp)) != std::string::npos);
    s.faulted = before.faulted;
    s.fault = before.fault;
    CHECK(s == before);  // nothing moved
  }
}
