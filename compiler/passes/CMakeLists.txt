# weave::compiler: the pass pipeline from a surface to a knitting map.
add_library(weave_compiler src/surface.cpp)
add_library(weave::compiler ALIAS weave_compiler)
target_include_directories(weave_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_compiler PUBLIC weave::wcode weave::geom weave::lang PRIVATE fmt::fmt)
weave_warnings(weave_compiler)
