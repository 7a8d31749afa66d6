// Every number of a machine profile has a documented physical range (issue 15 item 3).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"
#include "weave/hal/profile.hpp"

using namespace weave;
using hal::Profile;

namespace {

// Writes `json` to a profile file and loads it; "" when it loads, else the error text.
std::string load_error(const std::string& json) {
  const std::string path = "/tmp/weave-test-ranges-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << json;
  try {
    Profile::load(path);
    std::remove(path.c_str());
    return "";
  } catch (const diag::UserError& e) {
    std::remove(path.c_str());
    return e.diagnostics().str();
  }
}

// {"a": {"b": v}} for key "a.b", {"a": v} for "a".
std::string json_for(std::string_view key, const std::string& v) {
  const auto dot = key.find('.');
  if (dot == std::string_view::npos) return fmt::format(R"({{"{}": {}}})", key, v);
  return fmt::format(R"({{"{}": {{"{}": {}}}}})", key.substr(0, dot), key.substr(dot + 1), v);
}

}  // namespace

TEST_CASE("profile: every key has a lower and an upper bound, refused with the key and the range", "[hal][profile]") {
  REQUIRE(Profile::keys().size() >= 18);
  for (const hal::ProfileKey& k : Profile::keys()) {
    INFO(k.key);
    REQUIRE(k.min > 0);
    REQUIRE(k.max > k.min);
    REQUIRE(std::isfinite(k.max));
    const bool height = k.key.find("stitch_height") != std::string_view::npos;
    // The bounds themselves load (a stitch height only inside the min..max range it must keep).
    if (!height) {
      CHECK(load_error(json_for(k.key, fmt::format("{}", k.max))).empty());
      CHECK(load_error(json_for(k.key, fmt::format("{}", k.min))).empty());
    }
    for (const std::string bad : {std::string("1e308"), std::string("-1"), std::string("0"), fmt::format("{}", k.max * 2)}) {
      const std::string err = load_error(json_for(k.key, bad));
      CHECK_THAT(err, Catch::Contains(fmt::format("profile key `{}` must be", k.key)) &&
                          Catch::Contains(fmt::format("{}..", k.min == std::floor(k.min) ? fmt::format("{}", k.min)
                                                                                           : fmt::format("{}", k.min))));
    }
    CHECK_THAT(load_error(json_for(k.key, "\"fast\"")), Catch::Contains(fmt::format("profile key `{}` must be", k.key)));
  }
  CHECK_THAT(load_error(R"({"timings_s": {"shuttle_travel": 1e308}})"),
             Catch::Contains("`timings_s.shuttle_travel` must be a number in 0.001..3600 s, not 1e+308"));
  CHECK_THAT(load_error(R"({"warps": 2.5})"), Catch::Contains("`warps` must be an integer in 1..10000"));
  CHECK_THAT(load_error(R"({"stitch_height_min_mm": 3, "stitch_height_max_mm": 2})"),
             Catch::Contains("stitch_height_min_mm 3 mm is more than stitch_height_max_mm 2 mm"));
  CHECK_THAT(load_error(R"({"stitch_height_mm": 9})"),
             Catch::Contains("stitch_height_mm 9 mm is outside the machine's stitch height range 0.5..4 mm"));
}

TEST_CASE("profile: the slowest machine a profile can describe still has a finite estimate", "[hal][profile]") {
  std::string timings;
  for (const hal::ProfileKey& k : Profile::keys())
    if (k.key.rfind("timings_s.", 0) == 0)
      timings += fmt::format("{}\"{}\": {}", timings.empty() ? "" : ", ", k.key.substr(10), k.max);
  const std::string path = "/tmp/weave-test-slow-" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << "{\"stitch_height_max_mm\": 50, \"timings_s\": {" << timings << "}}";
  const Profile p = Profile::load(path);
  std::remove(path.c_str());
  const std::vector<Profile::Row> rows(100000, Profile::Row{});
  const double s = p.estimate_s(rows, 100000, 50);
  CHECK(std::isfinite(s));
  CHECK(s > 1e9);
}

TEST_CASE("profile: a number beyond double is a user error naming the file, not a crash", "[hal][profile]") {
  // Found by fuzz.profile (fuzz/regress/profile/number-overflow.json): nlohmann's out_of_range escaped.
  const std::string e = load_error(R"({"timings_s": {"clamp": 1e400}})");
  CHECK(e.find("machine profile: it holds a number too large to read") != std::string::npos);
  CHECK(e.find("json.exception") == std::string::npos);
  CHECK(load_error(R"({"warps": 99999999999999999999999})").find("`warps`") != std::string::npos);
}
