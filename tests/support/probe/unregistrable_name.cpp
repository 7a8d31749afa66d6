// A test executable whose one test case has a name ctest would split: the shared main must refuse to run it.
#include <catch2/catch.hpp>

TEST_CASE("probe: this name; split by ctest", "[probe]") { CHECK(true); }
