# tests/cli: end-to-end tests of the weave executable.
weave_test(test_cli_values
  SOURCES values_cli_test.cpp
  LIBS weave::runtime weave::hal nlohmann_json::nlohmann_json)
weave_test(test_cli_fmt
  SOURCES fmt_cli_test.cpp
  LIBS weave::diag)
weave_test(test_cli_docs
  SOURCES docs_cli_test.cpp
  LIBS weave::diag)
target_compile_definitions(test_cli_docs PRIVATE WEAVE_MAN_DIR="${WEAVE_MAN_DIR}" WEAVE_COMPLETION="${WEAVE_COMPLETION}"
  WEAVE_PROJECT_VERSION="${PROJECT_VERSION}")
weave_test(test_cli_watch
  SOURCES watch_test.cpp watch_cli_test.cpp
  LIBS weave::watch weave::diag nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(test_cli_watch PRIVATE ${PROJECT_SOURCE_DIR}/tests/compiler/wcode)
