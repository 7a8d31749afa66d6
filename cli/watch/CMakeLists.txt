# weave::watch: `weave watch` as a library: per-piece rounds, the inotify folder watch and the HTTP server. The HTTP
# is cpp-httplib's (Debian libcpp-httplib-dev: the header and a shared library, found with pkg-config), in a module
# of its own, libweave-watch-http.so, that Server loads with dlopen: Debian's library is built with OpenSSL and
# initialises it when loaded, which no command but `watch --serve` should pay for. The module is left next to
# build/weave and installed to LIBDIR/weave; weave::watch itself is not installed: only the CLI links it.
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(weave_watch_http MODULE src/http_module.cpp)
set_target_properties(weave_watch_http PROPERTIES OUTPUT_NAME weave-watch-http PREFIX lib
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(weave_watch_http PRIVATE PkgConfig::CPPHTTPLIB Threads::Threads)
weave_warnings(weave_watch_http)
install(TARGETS weave_watch_http LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/weave)

add_library(weave_watch
  src/incremental.cpp
  src/folder_watch.cpp
  src/server.cpp)
add_library(weave::watch ALIAS weave_watch)
add_dependencies(weave_watch weave_watch_http)
target_include_directories(weave_watch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(weave_watch PRIVATE WEAVE_WATCH_HTTP_INSTALL_DIR="${CMAKE_INSTALL_LIBDIR}/weave"
                           WEAVE_WATCH_HTTP_BUILD_FILE="$<TARGET_FILE:weave_watch_http>")
target_link_libraries(weave_watch PUBLIC weave::lang weave::pipeline weave::diag
                      PRIVATE fmt::fmt nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
weave_warnings(weave_watch)
