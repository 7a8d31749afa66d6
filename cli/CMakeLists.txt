# The thin `weave` executable over the libraries; left at build/weave.
add_executable(weave
  main.cpp
  cmd_knit2wcode.cpp
  cmd_check.cpp
  cmd_compile.cpp
  cmd_run.cpp
  cmd_repl.cpp
  cmd_mcu_emulator.cpp
  cmd_export.cpp
  cmd_predict.cpp
  json_summary.cpp
)
target_link_libraries(weave PRIVATE weave::lang weave::pipeline weave::predict weave::wcode weave::compiler weave::exports weave::runtime weave::hal weave::mcu_emulator CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
set_target_properties(weave PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
weave_warnings(weave)
