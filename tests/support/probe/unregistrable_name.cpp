// A test executable with a test case whose name ctest would split, and a hidden one: the shared main must refuse to run it.
#include <catch2/catch.hpp>

TEST_CASE("probe: this name; split by ctest", "[probe]") { CHECK(true); }
TEST_CASE("probe: hidden from ctest", "[probe][.]") { CHECK(true); }
