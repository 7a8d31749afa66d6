# weave::diag: the bottom layer every other one links: diagnostics, "did you mean", source loading, durable files.
set(WEAVE_DIAG_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/diagnostics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/suggest.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/atomic_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/file_lock.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/file_text.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/read_input.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/source_cache.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/terminal.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/numbers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/crc32.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/data_dir.cpp
)
# Exported so that tests/lang can build a sanitized copy of the front end (with its diagnostics).
set(WEAVE_DIAG_SOURCES ${WEAVE_DIAG_SOURCES} CACHE INTERNAL "sources of weave::diag")

add_library(weave_diag ${WEAVE_DIAG_SOURCES})
add_library(weave::diag ALIAS weave_diag)
weave_public_headers(weave_diag ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_diag PUBLIC fmt::fmt PRIVATE Threads::Threads)
weave_warnings(weave_diag)
