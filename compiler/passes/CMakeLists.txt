# weave::compiler: the pass pipeline from warp isocurves to a knitting map (one pass per file pair).
find_package(TBB REQUIRED)
add_library(weave_compiler
  src/sample_warps.cpp
  src/link_strips.cpp
  src/build_knit_map.cpp
  src/length_control.cpp
  src/weave_from_mesh.cpp
  src/stitch_output.cpp
  src/surface.cpp)
add_library(weave::compiler ALIAS weave_compiler)
weave_public_headers(weave_compiler ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_compiler PUBLIC weave::wcode weave::geom weave::diag Eigen3::Eigen PRIVATE fmt::fmt TBB::tbb)
weave_warnings(weave_compiler)
