# weave::lang: the .weave recipe front end (PEGTL grammar -> syntax tree -> typed recipe, weave::recipe).
add_subdirectory(recipe)

set(WEAVE_LANG_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/builder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/parse.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/format.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analyze.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analyze_imports.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analyze_units.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analyze_definitions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analyze_builtins.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analyze_pieces.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/vocabulary.cpp
)
# Exported so that tests/lang can build a sanitized copy of the front end.
set(WEAVE_LANG_SOURCES ${WEAVE_LANG_SOURCES} CACHE INTERNAL "sources of weave::lang")
set(WEAVE_STDLIB_DIR "${PROJECT_SOURCE_DIR}/stdlib" CACHE PATH "Where weave finds its standard library modules")

add_library(weave_lang ${WEAVE_LANG_SOURCES})
add_library(weave::lang ALIAS weave_lang)
weave_public_headers(weave_lang ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(weave_lang PRIVATE WEAVE_STDLIB_DIR="${WEAVE_STDLIB_DIR}")
target_link_libraries(weave_lang PUBLIC weave::recipe weave::diag fmt::fmt PRIVATE taocpp::pegtl)
weave_warnings(weave_lang)
add_subdirectory(lsp)
