# tests/compiler/exports: tests of compiler/exports (weave::exports), plus every example end to end with headless Chromium.
weave_test(test_exports
  SOURCES
    exports_test.cpp
    examples_test.cpp
    page_test.cpp
  LIBS weave::exports weave::wcode PNG::PNG nlohmann_json::nlohmann_json Threads::Threads
)
target_include_directories(test_exports PRIVATE ${PROJECT_SOURCE_DIR}/tests/compiler/wcode)
