# weave::hal: one interface per machine capability, with the simulator backend. Placeholder.
add_library(weave_hal src/placeholder.cpp)
add_library(weave::hal ALIAS weave_hal)
target_include_directories(weave_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_hal PUBLIC weave::lang fmt::fmt)
weave_warnings(weave_hal)
