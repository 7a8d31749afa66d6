// A test executable whose one test case checks nothing: the shared main must make it fail.
#include <catch2/catch.hpp>

TEST_CASE("probe: checks nothing", "[probe]") {}
