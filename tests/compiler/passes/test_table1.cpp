// The paper's Table 1 through `weave compile examples/table1/*.weave`: thread counts within 3 %, valid maps.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "data_path.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {

/// Compiles examples/table1/<recipe>.weave with the CLI; returns its knitting map.
wcode::KnitMap compile(const std::string& recipe, const std::string& piece) {
  const fs::path out = fs::temp_directory_path() / ("weave_table1_" + recipe);
  fs::remove_all(out);
  const std::string cmd = test::weave_exe() + " compile -q " + test::source_path("examples/table1/" + recipe + ".weave") +
                          " -o " + out.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto knit = wcode::load_knit((out / (piece + ".knit")).string());
  REQUIRE(fs::exists(out / (piece + ".wcode")));
  return knit.map;
}

void check_counts(const wcode::KnitMap& K, int weft, int warp) {
  INFO("weft rows " << K.rows() + 1 << " (paper " << weft << "), warps " << K.cols() + 1 << " (paper " << warp << ")");
  CHECK(std::abs(K.rows() + 1 - weft) <= 0.03 * weft);
  CHECK(std::abs(K.cols() + 1 - warp) <= 0.03 * warp);
  CHECK(wcode::check_knit(K).ok());
}

}  // namespace

TEST_CASE("table 1: hemisphere 138 x 72", "[passes][table1]") { check_counts(compile("hemisphere_72", "hemisphere"), 138, 72); }
TEST_CASE("table 1: vest front 170 x 71", "[passes][table1]") { check_counts(compile("vest_front_71", "vest_front"), 170, 71); }
TEST_CASE("table 1: vest back 173 x 72", "[passes][table1]") { check_counts(compile("vest_back_72", "vest_back"), 173, 72); }
TEST_CASE("table 1: hemisphere 276 x 144", "[passes][table1][slow][.]") { check_counts(compile("hemisphere_144", "hemisphere"), 276, 144); }
TEST_CASE("table 1: vest front 340 x 142", "[passes][table1][slow][.]") { check_counts(compile("vest_front_142", "vest_front"), 340, 142); }
TEST_CASE("table 1: vest back 346 x 144", "[passes][table1][slow][.]") { check_counts(compile("vest_back_144", "vest_back"), 346, 144); }
TEST_CASE("table 1: triple peak 190 x 58", "[passes][table1][slow][.]") { check_counts(compile("triple_peak_58", "triple_peak"), 190, 58); }
TEST_CASE("table 1: triple peak 380 x 116", "[passes][table1][slow][.]") { check_counts(compile("triple_peak_116", "triple_peak"), 380, 116); }
