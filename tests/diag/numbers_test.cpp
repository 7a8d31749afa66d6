// The one number formatter of messages and the JSON number tidier (issue 15 items 12 and 19).
#include <catch2/catch.hpp>

#include <limits>

#include <nlohmann/json.hpp>

#include "weave/diag/numbers.hpp"

using namespace weave;

TEST_CASE("numbers: integers as integers, fixed-point decimals, never 300 digits", "[diag][numbers]") {
  CHECK(diag::number(100) == "100");
  CHECK(diag::number(2391990.0) == "2391990");
  CHECK(diag::number(2.5) == "2.5");
  CHECK(diag::number(7.28) == "7.28");
  CHECK(diag::number(10.399999999999999) == "10.4");
  CHECK(diag::number(1.0 / 3) == "0.333");
  CHECK(diag::number(1.0 / 3, 1) == "0.3");
  CHECK(diag::number(-0.0001) == "-0.0001");
  CHECK(diag::number(0) == "0");
  CHECK(diag::mm(0.002) == "0.002 mm");
  CHECK(diag::number(std::numeric_limits<double>::max()) == "1.79769e+308");
  CHECK(diag::number(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(diag::number(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(diag::number(1e15).size() < 15);
}

TEST_CASE("numbers: lengths, counts and ranges read as English", "[diag][numbers]") {
  CHECK(diag::mm(2) == "2 mm");
  CHECK(diag::mm(144.5612) == "144.56 mm");
  CHECK(diag::mm(2.39199e+06) == "2391990 mm");
  CHECK(diag::count(1, "row") == "1 row");
  CHECK(diag::count(0, "row") == "0 rows");
  CHECK(diag::count(3, "warp") == "3 warps");
  CHECK(diag::count(2, "mesh", "meshes") == "2 meshes");
  CHECK(diag::range(2, 2, "mm") == "2 mm");
  CHECK(diag::range(2, 2.0000001, "mm") == "2 mm");
  CHECK(diag::range(0.5, 4, "mm") == "0.5..4 mm");
  CHECK(diag::range(1, 10000) == "1..10000");
}

TEST_CASE("numbers: JSON numbers without float noise, counts as integers", "[diag][numbers][json]") {
  CHECK(diag::tidy(10.399999999999999) == 10.4);
  CHECK(diag::tidy(0.1 + 0.2) == 0.3);
  CHECK(diag::tidy(1e-9) == 1e-9);
  nlohmann::ordered_json j = {{"columns", 70.0}, {"length_mm", 10.399999999999999},
                              {"nested", {{"a", {1.0, 2.5, 0.30000000000000004}}}}, {"name", "x"}, {"big", 1e300}};
  diag::tidy_numbers(j);
  CHECK(j.dump() == R"({"columns":70,"length_mm":10.4,"nested":{"a":[1,2.5,0.3]},"name":"x","big":1e+300})");
  CHECK(j["columns"].is_number_integer());
}
