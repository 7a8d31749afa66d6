# weave::lang: diagnostics and the .weave recipe front end (PEGTL).
add_library(weave_lang
  src/diagnostics.cpp
)
add_library(weave::lang ALIAS weave_lang)
target_include_directories(weave_lang PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_lang PUBLIC fmt::fmt PRIVATE taocpp::pegtl)
weave_warnings(weave_lang)
