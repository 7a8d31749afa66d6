# fuzz/: one LLVMFuzzerTestOneInput per parser (targets.txt lists them with their seeds).
# Normal build: each links with driver.cpp (replay seeds + regressions, then a few seconds of
# mutations) and is a ctest entry `fuzz.NAME`. WEAVE_FUZZ=ON (clang): each links with libFuzzer
# for `make fuzz` (fuzz/run).
set(WEAVE_FUZZ_TEST_SECONDS 2 CACHE STRING "Seconds of mutations each fuzz target gets in ctest")

set(fuzz_libs_recipe weave::lang)
set(fuzz_libs_format weave::lang)
set(fuzz_libs_lsp weave::lsp)
set(fuzz_libs_knit weave::wcode)
set(fuzz_libs_wcode weave::wcode)
set(fuzz_libs_profile weave::hal)
set(fuzz_libs_state weave::hal)
set(fuzz_libs_journal weave::runtime)
set(fuzz_libs_link_host weave::protocol)
set(fuzz_libs_link_firmware weave::firmware_core)
if(WEAVE_FUZZ)
  # The mesh readers only (three TUs), not the whole geometry library: a fuzz build stays small.
  find_package(CGAL REQUIRED)
  find_package(TBB REQUIRED)  # the OBJ reader reads a big file in two halves
  set(fuzz_sources_mesh ${PROJECT_SOURCE_DIR}/compiler/geom/src/read_mesh_file.cpp
                        ${PROJECT_SOURCE_DIR}/compiler/geom/src/read_text_mesh.cpp
                        ${PROJECT_SOURCE_DIR}/compiler/geom/src/read_ply_stl.cpp)
  set(fuzz_libs_mesh weave::diag weave::recipe Eigen3::Eigen fmt::fmt TBB::tbb)
  set(fuzz_include_mesh ${PROJECT_SOURCE_DIR}/compiler/geom/include ${PROJECT_SOURCE_DIR}/compiler/geom/src)
else()
  set(fuzz_libs_mesh weave::geom)
  # The readers' own headers (detail::read_text_mesh, read_ply, read_stl): the target reads from memory.
  set(fuzz_include_mesh ${PROJECT_SOURCE_DIR}/compiler/geom/src)
endif()

file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt fuzz_lines REGEX "^[a-z]")
set(fuzz_all)
foreach(line IN LISTS fuzz_lines)
  string(REGEX REPLACE "[ \t]+" ";" fields "${line}")
  list(POP_FRONT fields name)
  set(exe fuzz_${name})
  if(WEAVE_FUZZ)
    add_executable(${exe} ${name}.cpp ${fuzz_sources_${name}})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} ${name}.cpp driver.cpp)
  endif()
  target_link_libraries(${exe} PRIVATE ${fuzz_libs_${name}})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${fuzz_include_${name}})
  target_compile_definitions(${exe} PRIVATE WEAVE_FUZZ_RECIPE_DIR="${PROJECT_SOURCE_DIR}/tests/data/lang/good")
  weave_warnings(${exe})
  list(APPEND fuzz_all ${exe})
  if(WEAVE_BUILD_TESTS AND NOT WEAVE_FUZZ)
    set(seeds)
    foreach(seed IN LISTS fields)
      list(APPEND seeds ${PROJECT_SOURCE_DIR}/${seed})
    endforeach()
    add_test(NAME fuzz.${name}
             COMMAND ${exe} --seconds ${WEAVE_FUZZ_TEST_SECONDS} ${seeds} ${CMAKE_CURRENT_SOURCE_DIR}/regress/${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endforeach()
add_custom_target(fuzz_targets DEPENDS ${fuzz_all})
