// Tests of the shared interlock model: every refusal rule, and the effects of motions.
#include <catch2/catch.hpp>

#include "weave/hal/motion.hpp"
#include "weave/hal/profile.hpp"

using namespace weave::hal;

namespace {

MachineState homed(int warps = 4) {
  return apply(MachineState::power_up(warps), Motion::make_home(Side::left));
}

std::string why(const MachineState& s, const Motion& m) {
  auto r = refusal(s, m);
  return r ? *r : std::string();
}

}  // namespace

TEST_CASE("interlocks: a powered-up machine refuses every motion but reset and home", "[hal][interlocks]") {
  const auto s = MachineState::power_up(4);
  CHECK(why(s, Motion::make_platform(Platform::down)).find("not homed") != std::string::npos);
  CHECK(why(s, Motion::make_shuttle(Side::right, 8)).find("not homed") != std::string::npos);
  CHECK_FALSE(refusal(s, Motion::make_reset()));
  CHECK_FALSE(refusal(s, Motion::make_home(Side::left)));
}

TEST_CASE("interlocks: a faulted machine refuses everything but reset", "[hal][interlocks]") {
  auto s = homed();
  s.faulted = true;
  s.fault = "test";
  CHECK(why(s, Motion::make_home(Side::left)).find("faulted") != std::string::npos);
  CHECK(why(s, Motion::make_clamp(true)).find("faulted") != std::string::npos);
  CHECK_FALSE(refusal(s, Motion::make_reset()));
}

TEST_CASE("interlocks: each physical rule refuses its motion", "[hal][interlocks]") {
  const auto rest = homed();
  SECTION("solenoids need the platform down") {
    CHECK(why(rest, Motion::make_solenoids({1, 0, 1, 0})).find("platform is up") != std::string::npos);
  }
  SECTION("a selection wider than the machine is refused") {
    auto s = apply(rest, Motion::make_platform(Platform::down));
    CHECK(why(s, Motion::make_solenoids({1, 0, 1, 0, 1})).find("wider") != std::string::npos);
    CHECK(why(s, Motion::make_release({1, 0, 1, 0, 1}, 2)).find("wider") != std::string::npos);
  }
  SECTION("the shuttle needs a shed") {
    auto s = apply(rest, Motion::make_platform(Platform::down));
    CHECK(why(s, Motion::make_shuttle(Side::right, 8)).find("no shed") != std::string::npos);
  }
  SECTION("the shuttle can only travel to the other side") {
    CHECK(why(rest, Motion::make_shuttle(Side::left, 8)).find("already on the left") != std::string::npos);
    CHECK_FALSE(refusal(rest, Motion::make_shuttle(Side::right, 8)));
  }
  SECTION("the shuttle needs the reed back near the heddles") {
    auto s = apply(rest, Motion::make_reed(ReedPos::middle));
    CHECK(why(s, Motion::make_shuttle(Side::right, 8)).find("back near the heddles") != std::string::npos);
  }
  SECTION("the shuttle needs the limiters open and the clamp pressing") {
    auto s = apply(rest, Motion::make_limiters(true));
    CHECK(why(s, Motion::make_shuttle(Side::right, 8)).find("limiters are closed") != std::string::npos);
    auto t = rest;
    t.clamp_pressing = false;
    CHECK(why(t, Motion::make_shuttle(Side::right, 8)).find("clamp is lifted") != std::string::npos);
  }
  SECTION("the reed cannot pass closed limiters") {
    auto s = apply(rest, Motion::make_limiters(true));
    CHECK(why(s, Motion::make_reed(ReedPos::middle)).find("cannot pass") != std::string::npos);
  }
  SECTION("the middle blade holds only at the middle stop with the limiters closed") {
    CHECK(why(rest, Motion::make_blade(true)).find("only at the middle stop") != std::string::npos);
    auto s = apply(rest, Motion::make_reed(ReedPos::middle));
    CHECK(why(s, Motion::make_blade(true)).find("close them") != std::string::npos);
    s = apply(s, Motion::make_limiters(true));
    CHECK_FALSE(refusal(s, Motion::make_blade(true)));
  }
  SECTION("the clamp lifts only while the blade holds") {
    CHECK(why(rest, Motion::make_clamp(false)).find("middle blade holding") != std::string::npos);
  }
  SECTION("the reed pushes under the clamp only from the middle, holding, with the clamp lifted") {
    CHECK(why(rest, Motion::make_reed(ReedPos::under_clamp)).find("only from the middle") != std::string::npos);
    auto s = apply(rest, Motion::make_reed(ReedPos::middle));
    CHECK(why(s, Motion::make_reed(ReedPos::under_clamp)).find("must hold") != std::string::npos);
    s = apply(apply(s, Motion::make_limiters(true)), Motion::make_blade(true));
    CHECK(why(s, Motion::make_reed(ReedPos::under_clamp)).find("clamp is pressing") != std::string::npos);
    s = apply(s, Motion::make_clamp(false));
    CHECK_FALSE(refusal(s, Motion::make_reed(ReedPos::under_clamp)));
    SECTION("and while holding the reed cannot go back, the limiters cannot open, the platform cannot move") {
      s = apply(s, Motion::make_reed(ReedPos::under_clamp));
      CHECK(why(s, Motion::make_reed(ReedPos::near_heddle)).find("release it") != std::string::npos);
      CHECK(why(s, Motion::make_limiters(false)).find("release it") != std::string::npos);
      CHECK(why(s, Motion::make_platform(Platform::down)).find("release it") != std::string::npos);
      CHECK(why(s, Motion::make_blade(false)).find("press it") != std::string::npos);
      CHECK(why(s, Motion::make_release({1, 1, 1, 1}, 2)).find("limiters are closed") != std::string::npos);
    }
  }
  SECTION("warp thread moves only with the clamp pressing, and pulls only what was paid out") {
    CHECK_FALSE(refusal(rest, Motion::make_release({1, 1, 0, 0}, 2)));
    CHECK(why(rest, Motion::make_pull({1, 0, 0, 0}, 2)).find("only 0 mm") != std::string::npos);
    CHECK(why(rest, Motion::make_release({1, 0, 0, 0}, 0)).find("positive") != std::string::npos);
  }
  SECTION("the platform moves only with the reed back and the limiters open") {
    auto s = apply(rest, Motion::make_reed(ReedPos::middle));
    CHECK(why(s, Motion::make_platform(Platform::down)).find("move it back") != std::string::npos);
    auto t = apply(rest, Motion::make_limiters(true));
    CHECK(why(t, Motion::make_platform(Platform::down)).find("limiters are closed") != std::string::npos);
  }
}

TEST_CASE("interlocks: the effects of a row of motions", "[hal][interlocks]") {
  auto s = homed();
  s = apply(s, Motion::make_platform(Platform::down));
  s = apply(s, Motion::make_solenoids({0, 1, 0, 1}));
  CHECK(s.lifted == WarpBits{0, 0, 0, 0});
  s = apply(s, Motion::make_platform(Platform::up));
  CHECK(s.lifted == WarpBits{0, 1, 0, 1});
  s = apply(s, Motion::make_release({1, 1, 0, 1}, 2.5));
  CHECK(s.paid_out_mm == std::vector<double>{2.5, 2.5, 0, 2.5});
  s = apply(s, Motion::make_shuttle(Side::right, 8));
  CHECK(s.shuttle == Side::right);
  CHECK(s.weft_mm == 8);
  CHECK(s.travels == 1);
}

TEST_CASE("interlocks: per-motion durations sum to Table 2's minute per row", "[hal][timing]") {
  const Profile p = Profile::prototype();
  const Timings& t = p.timings;
  const double b = 2 * t.platform_s + t.solenoids_s;
  const double c = t.beam_s_per_mm * p.stitch_height_mm;
  const double d = t.shuttle_travel_s + t.reed_to_middle_s + 2 * t.limiters_s + 2 * t.blade_s + 2 * t.clamp_s +
                   t.reed_under_clamp_s + t.reed_back_s;
  const double per_row = b + c + d;
  CHECK(per_row == Approx(60.9).margin(0.01));
  // Table 2: the 138-row hemisphere takes 140 min on the prototype (cotton weft).
  const double hemisphere_min = (138 * per_row + t.reset_s + t.home_s + t.park_s) / 60;
  CHECK(hemisphere_min == Approx(140).epsilon(0.15));
  CHECK(duration_s(homed(), Motion::make_clamp(true), p) == 0);  // already there
}
