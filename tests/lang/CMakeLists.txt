# Tests of weave::lang: grammar, analysis, the corpus of broken recipes, docs examples, `weave compile` and the formatter.
weave_test(test_lang
  SOURCES grammar_test.cpp analyze_test.cpp corpus_test.cpp compile_test.cpp docs_test.cpp values_test.cpp format_test.cpp editors_test.cpp
  LIBS weave::lang weave::pipeline taocpp::pegtl)

# The corpus again, through a copy of the front end built with AddressSanitizer and
# UndefinedBehaviorSanitizer (front end only: light enough for every test run).
set(WEAVE_LANG_SAN_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
add_library(weave_lang_sanitized OBJECT ${WEAVE_DIAG_SOURCES} ${WEAVE_RECIPE_SOURCES} ${WEAVE_LANG_SOURCES})
target_include_directories(weave_lang_sanitized PUBLIC ${PROJECT_SOURCE_DIR}/diag/include ${PROJECT_SOURCE_DIR}/lang/recipe/include ${PROJECT_SOURCE_DIR}/lang/include)
target_compile_definitions(weave_lang_sanitized PRIVATE WEAVE_STDLIB_DIR="${WEAVE_STDLIB_DIR}")
target_compile_options(weave_lang_sanitized PRIVATE ${WEAVE_LANG_SAN_FLAGS} -O1)
target_link_libraries(weave_lang_sanitized PUBLIC fmt::fmt taocpp::pegtl)
add_executable(test_lang_sanitized corpus_test.cpp grammar_test.cpp $<TARGET_OBJECTS:weave_lang_sanitized>
               $<TARGET_OBJECTS:weave_test_main>)
target_link_libraries(test_lang_sanitized PRIVATE Catch2::Catch2 fmt::fmt taocpp::pegtl)
target_include_directories(test_lang_sanitized PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/diag/include ${PROJECT_SOURCE_DIR}/lang/recipe/include ${PROJECT_SOURCE_DIR}/lang/include)
target_compile_definitions(test_lang_sanitized PRIVATE WEAVE_CORPUS_FRONT_END_ONLY
  WEAVE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data" WEAVE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}" WEAVE_EXE="")
target_compile_options(test_lang_sanitized PRIVATE ${WEAVE_LANG_SAN_FLAGS})
target_link_options(test_lang_sanitized PRIVATE -fsanitize=address,undefined)
weave_warnings(test_lang_sanitized)
catch_discover_tests(test_lang_sanitized TEST_PREFIX "asan+ubsan: " DISCOVERY_MODE PRE_TEST
                     PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
add_subdirectory(lsp)
