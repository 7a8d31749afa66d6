// Tests of backend selection by name and of machine profiles.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "weave/hal/backends.hpp"
#include "weave/diag/diagnostics.hpp"

using namespace weave::hal;

TEST_CASE("backends: sim opens, mcu and gpio need a device", "[hal][backends]") {
  auto m = open_backend("sim", Profile::prototype(), {});
  REQUIRE(m);
  CHECK(m->backend_name() == "sim");
  CHECK(m->jacquard().hooks() == 100);
  CHECK(m->beams().beams() == 100);
  CHECK_THROWS_WITH(open_backend("mcu", Profile::prototype(), {}), Catch::Contains("needs --device"));
  CHECK_THROWS_WITH(open_backend("gpio", Profile::prototype(), {}), Catch::Contains("backend `gpio` needs --device"));
  CHECK_THROWS_WITH(open_backend("serial", Profile::prototype(), {}), Catch::Contains("unknown backend `serial`"));
}

TEST_CASE("profile: JSON keys override the prototype, bad keys are refused", "[hal][profile]") {
  const std::string path = "/tmp/weave-test-profile-" + std::to_string(::getpid()) + ".json";
  {
    std::ofstream(path) << R"({"name": "bench", "warps": 16, "timings_s": {"shuttle_travel": 10}})";
  }
  Profile p = Profile::load(path);
  CHECK(p.name == "bench");
  CHECK(p.warps == 16);
  CHECK(p.timings.shuttle_travel_s == 10);
  CHECK(p.timings.home_s == Profile::prototype().timings.home_s);
  {
    std::ofstream(path) << R"({"timings_s": {"warp_speed": 1}})";
  }
  CHECK_THROWS_WITH(Profile::load(path), Catch::Contains("unknown timing `warp_speed`"));
  {
    std::ofstream(path) << R"({"warps": -3})";
  }
  CHECK_THROWS_WITH(Profile::load(path), Catch::Contains("warps"));
  std::remove(path.c_str());
  CHECK_THROWS_WITH(Profile::load(path), Catch::Contains("cannot read"));
}
