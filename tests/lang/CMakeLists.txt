# Tests of weave::lang: grammar, analysis, the corpus of broken recipes, docs examples, and `weave compile`.
weave_test(test_lang
  SOURCES diagnostics_test.cpp grammar_test.cpp analyze_test.cpp corpus_test.cpp compile_test.cpp docs_test.cpp
  LIBS weave::lang weave::lang_driver taocpp::pegtl)

# The corpus again, through a copy of the front end built with AddressSanitizer and
# UndefinedBehaviorSanitizer (front end only: light enough for every test run).
set(WEAVE_LANG_SAN_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
add_library(weave_lang_sanitized OBJECT ${WEAVE_LANG_SOURCES})
target_include_directories(weave_lang_sanitized PUBLIC ${PROJECT_SOURCE_DIR}/lang/include)
target_compile_definitions(weave_lang_sanitized PRIVATE WEAVE_STDLIB_DIR="${WEAVE_STDLIB_DIR}")
target_compile_options(weave_lang_sanitized PRIVATE ${WEAVE_LANG_SAN_FLAGS} -O1)
target_link_libraries(weave_lang_sanitized PUBLIC fmt::fmt taocpp::pegtl)
weave_test(test_lang_sanitized
  SOURCES corpus_test.cpp grammar_test.cpp $<TARGET_OBJECTS:weave_lang_sanitized>
  LIBS fmt::fmt taocpp::pegtl)
target_include_directories(test_lang_sanitized PRIVATE ${PROJECT_SOURCE_DIR}/lang/include)
target_compile_definitions(test_lang_sanitized PRIVATE WEAVE_CORPUS_FRONT_END_ONLY)
target_compile_options(test_lang_sanitized PRIVATE ${WEAVE_LANG_SAN_FLAGS})
target_link_options(test_lang_sanitized PRIVATE -fsanitize=address,undefined)
