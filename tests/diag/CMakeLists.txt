# tests/diag: the bottom layer (diagnostic format, error types).
weave_test(test_diag
  SOURCES diagnostics_test.cpp numbers_test.cpp files_test.cpp data_dir_test.cpp suggest_test.cpp
  LIBS weave::diag nlohmann_json::nlohmann_json)
