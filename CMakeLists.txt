# weave: compiler, runtime and machine interface for computer-controlled 3D surface weaving.
cmake_minimum_required(VERSION 3.20)
project(weave VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(WEAVE_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(WEAVE_TOP_LEVEL ON)
endif()
option(WEAVE_BUILD_TESTS "Build the Catch2 test suite" ${WEAVE_TOP_LEVEL})
option(WEAVE_BUILD_BENCH "Build the benchmarks in bench/" ${WEAVE_TOP_LEVEL})
option(WEAVE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WEAVE_WITH_GPIO "Build the libgpiod bench-rig backend" ON)
option(WEAVE_FUZZ "Build the fuzz targets with libFuzzer (clang only; `make fuzz`)" OFF)

find_program(WEAVE_CCACHE ccache)
if(WEAVE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${WEAVE_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(WeaveWarnings)
include(GNUInstallDirs)
include(WeavePackage)

find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(pegtl REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)  # the tests decode the pictures with libpng (weave writes them with libdeflate)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
include(WeaveMetis)  # METIS (libmetis-dev): the fill-reducing ordering of the shape prediction's factor

# The Python module (python/, `import weave`) needs every library built position-independent. Not in the
# sanitized or fuzz builds: an instrumented module cannot load into an uninstrumented interpreter.
set(WEAVE_PYTHON_DEFAULT ${WEAVE_TOP_LEVEL})
if(WEAVE_SANITIZE OR WEAVE_FUZZ)
  set(WEAVE_PYTHON_DEFAULT OFF)
endif()
option(WEAVE_PYTHON "Build the Python module (pybind11, NumPy)" ${WEAVE_PYTHON_DEFAULT})
if(WEAVE_PYTHON)
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, where python3-numpy and python3-pytest install
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG)
  if(NOT pybind11_FOUND OR NOT Python_NumPy_FOUND)
    message(STATUS "pybind11 or NumPy not found: the Python module is not built and its test fails (scripts/bootstrap installs pybind11-dev, python3-numpy)")
    set(WEAVE_PYTHON OFF)
    set(WEAVE_PYTHON_MISSING ON)
  else()
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  endif()
endif()

if(WEAVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WEAVE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WEAVE_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback in every library a target links; the targets add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the tests and the CLI find shipped data (stdlib modules, examples).
set(WEAVE_SOURCE_DIR ${PROJECT_SOURCE_DIR})

add_subdirectory(diag)
add_subdirectory(lang)
add_subdirectory(compiler)
add_subdirectory(firmware)
add_subdirectory(hal)
add_subdirectory(runtime)
add_subdirectory(cli)
if(WEAVE_PYTHON)
  add_subdirectory(python)
endif()

# `make install` and cpack install what is built, never build (`make package` still builds all first):
# the .deb test runs cpack inside ctest, after the build.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
# What `cmake --install` adds beside bin/weave (cli/) and the firmware images (firmware/arm/):
# the standard library, the docs and examples (docs/install.md).
install(DIRECTORY stdlib/ DESTINATION ${CMAKE_INSTALL_DATADIR}/weave/stdlib FILES_MATCHING PATTERN "*.weave")
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
weave_install_package()
include(WeavePackaging)  # `make package`: the .deb

if(WEAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WEAVE_BUILD_TESTS OR WEAVE_FUZZ)
  add_subdirectory(fuzz)  # ctest entries fuzz.*, or the libFuzzer binaries of `make fuzz`
endif()
if(WEAVE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
