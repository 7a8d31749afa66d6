# tests/runtime: the HAL (interlocks, simulator, backends) and the runtime (lowering, executor, journal, CLI, REPL).
weave_test(test_hal
  SOURCES hal/interlocks_test.cpp hal/interlock_table_test.cpp hal/refusals_test.cpp hal/sim_test.cpp hal/backends_test.cpp hal/profile_ranges_test.cpp
  LIBS weave::hal fmt::fmt)
weave_test(test_runtime
  SOURCES executor_test.cpp journal_test.cpp cli_run_test.cpp cli_options_test.cpp repl_test.cpp
  LIBS weave::runtime weave::hal nlohmann_json::nlohmann_json)
# Issue 15's output and console behaviour, end to end (devices, links, all or nothing, messages, signals, locks, colour).
weave_test(test_outputs
  SOURCES outputs_test.cpp durability_test.cpp inputs_test.cpp
  LIBS weave::runtime weave::hal weave::pipeline weave::lang nlohmann_json::nlohmann_json)
