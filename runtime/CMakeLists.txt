# weave::runtime: executes W-code on a HAL backend (journal, progress, REPL). Placeholder.
add_library(weave_runtime src/placeholder.cpp)
add_library(weave::runtime ALIAS weave_runtime)
target_include_directories(weave_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_runtime PUBLIC weave::wcode weave::hal weave::lang fmt::fmt)
weave_warnings(weave_runtime)
