# weave::geom: CGAL-based geometry (mesh IO and checks, geodesic field, darts, isocurves). Placeholder.
add_library(weave_geom src/placeholder.cpp)
add_library(weave::geom ALIAS weave_geom)
target_include_directories(weave_geom PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_geom PUBLIC weave::lang Eigen3::Eigen)
weave_warnings(weave_geom)
