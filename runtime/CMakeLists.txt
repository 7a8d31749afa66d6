# weave::runtime: lowers W-code to motions and executes it on a HAL backend (journal, resume, console, REPL).
add_library(weave_runtime
  src/plan.cpp
  src/executor.cpp
  src/journal.cpp
  src/digest.cpp
  src/report.cpp
  src/load.cpp
  src/console.cpp
  src/repl.cpp
  src/repl_input.cpp
)
add_library(weave::runtime ALIAS weave_runtime)
weave_public_headers(weave_runtime ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_runtime PUBLIC weave::wcode weave::hal weave::diag fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
target_link_libraries(weave_runtime PRIVATE PkgConfig::LIBEDIT)
weave_warnings(weave_runtime)
