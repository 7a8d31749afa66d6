// Tests of mesh input and surface checks.
#include <catch2/catch.hpp>
