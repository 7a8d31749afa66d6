# firmware/: the MCU firmware. The portable core (protocol, queue, executor, interlocks, watchdog)
# builds here natively for the host; the ARM images (boards qemu and f103) are a separate
# toolchain sub-build (firmware/arm) run when arm-none-eabi-gcc is installed.
add_library(weave_protocol protocol/src/protocol.cpp)
add_library(weave::protocol ALIAS weave_protocol)
# The status frame carries the interlocks' Pose: the one freestanding header of hal/ (no link to weave::hal).
weave_public_headers(weave_protocol ${CMAKE_CURRENT_SOURCE_DIR}/protocol/include)
target_include_directories(weave_protocol PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/hal/include>)  # installed by weave::hal
weave_warnings(weave_protocol)

# The core compiles the interlocks header of hal/ (one definition of the safety rules).
add_library(weave_firmware_core core/src/core.cpp boards/native/native.cpp)
add_library(weave::firmware_core ALIAS weave_firmware_core)
target_include_directories(weave_firmware_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include
  ${CMAKE_CURRENT_SOURCE_DIR}/boards/native ${PROJECT_SOURCE_DIR}/hal/include)
target_link_libraries(weave_firmware_core PUBLIC weave::protocol Threads::Threads)
weave_warnings(weave_firmware_core)

add_subdirectory(emulator)
add_subdirectory(arm)
