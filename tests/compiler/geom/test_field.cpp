// Tests of the geodesic field against closed forms and CGAL's exact geodesics.
#include <catch2/catch.hpp>
