# Tests mirror the source tree: one Catch2 executable per library, registered with ctest.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(weave_test_main OBJECT support/main.cpp)
target_link_libraries(weave_test_main PUBLIC Catch2::Catch2)

# weave_test(NAME SOURCES ... LIBS ...): one test executable, its cases discovered by ctest.
function(weave_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:weave_test_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    WEAVE_TEST_DATA_DIR="${CMAKE_CURRENT_FUNCTION_LIST_DIR}/data"
    WEAVE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
    WEAVE_EXE="$<TARGET_FILE:weave>")
  add_dependencies(${name} weave)
  weave_warnings(${name})
  catch_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_MODE PRE_TEST)
endfunction()

# The runner can fail: a test spec that matches no test case exits 2 and a test case that
# checks nothing exits 1 (main.cpp forces Catch's NoTests and NoAssertions warnings), and an executable with a test name ctest would split, or with a hidden
# `[.]` case not tagged [benchmark], refuses to run.
add_executable(test_probe_unregistrable_name support/probe/unregistrable_name.cpp $<TARGET_OBJECTS:weave_test_main>)
target_link_libraries(test_probe_unregistrable_name PRIVATE Catch2::Catch2)
add_test(NAME "catch: a test spec that matches no test case fails"
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:test_diag> "-DARG=no such test case"
                 -DEXPECT_RC=2 "-DEXPECT_OUTPUT=No test cases matched"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_failure.cmake)
add_test(NAME "catch: a test name containing a ctest list separator fails the run"
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:test_probe_unregistrable_name>
                 -DEXPECT_RC=1 "-DEXPECT_OUTPUT=unregistrable_name.cpp:4: test case .probe: this name. split by ctest. cannot be registered with ctest: it contains"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_failure.cmake)
add_test(NAME "catch: a hidden test case that is not a benchmark fails the run"
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:test_probe_unregistrable_name>
                 -DEXPECT_RC=1 "-DEXPECT_OUTPUT=test case .probe: hidden from ctest. cannot be registered with ctest: it is hidden"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_failure.cmake)
add_executable(test_probe_no_assertions support/probe/no_assertions.cpp $<TARGET_OBJECTS:weave_test_main>)
target_link_libraries(test_probe_no_assertions PRIVATE Catch2::Catch2)
add_test(NAME "catch: a test case that checks nothing fails"
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:test_probe_no_assertions>
                 -DEXPECT_RC=1 "-DEXPECT_OUTPUT=No assertions in test case .probe: checks nothing."
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_failure.cmake)

add_subdirectory(diag)
add_subdirectory(lang)
add_subdirectory(compiler)
add_subdirectory(runtime)
add_subdirectory(firmware)
if(WEAVE_WITH_GPIO)
  add_subdirectory(hal/gpio)
endif()
add_subdirectory(cli)
add_subdirectory(install)
if(WEAVE_PYTHON OR WEAVE_PYTHON_MISSING)
  add_subdirectory(python)
endif()
