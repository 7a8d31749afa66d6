# tests/runtime: the HAL (interlocks, simulator, backends) and the runtime (lowering, executor, journal, CLI, REPL).
weave_test(test_hal
  SOURCES hal/interlocks_test.cpp hal/refusals_test.cpp hal/sim_test.cpp hal/backends_test.cpp hal/profile_ranges_test.cpp
  LIBS weave::hal fmt::fmt)
weave_test(test_runtime
  SOURCES executor_test.cpp journal_test.cpp cli_run_test.cpp repl_test.cpp
  LIBS weave::runtime weave::hal nlohmann_json::nlohmann_json)
