# weave::watch: `weave watch` as a library: per-piece rounds, the inotify folder watch and the HTTP server (cpp-httplib,
# Debian libcpp-httplib-dev: the header and a shared library, found with pkg-config). Not installed: only the CLI links it.
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(weave_watch
  src/incremental.cpp
  src/folder_watch.cpp
  src/server.cpp)
add_library(weave::watch ALIAS weave_watch)
target_include_directories(weave_watch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_watch PUBLIC weave::lang weave::pipeline weave::diag
                      PRIVATE PkgConfig::CPPHTTPLIB fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
weave_warnings(weave_watch)
