# A program outside weave that uses the installed CMake package: find_package(weave CONFIG), weave::pipeline.
cmake_minimum_required(VERSION 3.20)
project(weave_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(weave 0.1 CONFIG REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE weave::pipeline weave::lang weave::runtime)
target_compile_definitions(consumer PRIVATE WEAVE_INSTALLED_STDLIB="${weave_STDLIB_DIR}")
