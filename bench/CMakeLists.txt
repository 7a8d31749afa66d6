# Benchmarks (not run by the test suite): `make bench` runs scripts/bench, which runs weave_bench.
add_executable(weave_bench table1.cpp)
target_link_libraries(weave_bench PRIVATE weave::compiler weave::wcode fmt::fmt)
target_compile_definitions(weave_bench PRIVATE WEAVE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
weave_warnings(weave_bench)

# The MCU link: round trip, frames/s, per-row overhead against the simulator.
add_executable(weave_bench_mcu mcu_link.cpp)
target_link_libraries(weave_bench_mcu PRIVATE weave::hal_mcu weave::mcu_emulator weave::runtime weave::hal fmt::fmt)
target_compile_definitions(weave_bench_mcu PRIVATE WEAVE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
weave_warnings(weave_bench_mcu)
# `source = auto` against the paper's planes, rotated frames and a 5-degree sweep (issue 16).
add_executable(weave_bench_source choose_source.cpp)
target_link_libraries(weave_bench_source PRIVATE weave::compiler weave::geom fmt::fmt)
target_include_directories(weave_bench_source PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(weave_bench_source PRIVATE WEAVE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
weave_warnings(weave_bench_source)
# The geodesic field passes alone, in process (A/B work on the march).
add_executable(weave_bench_field field.cpp)
target_link_libraries(weave_bench_field PRIVATE weave::pipeline weave::lang weave::geom fmt::fmt)
target_compile_definitions(weave_bench_field PRIVATE WEAVE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
weave_warnings(weave_bench_field)
# `weave lsp`: diagnostics latency after an edit, p50 and p95 over 100 edits (issue 24).
add_executable(weave_bench_lsp lsp.cpp)
target_link_libraries(weave_bench_lsp PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(weave_bench_lsp PRIVATE WEAVE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
weave_warnings(weave_bench_lsp)
