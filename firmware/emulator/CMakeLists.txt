# weave::mcu_emulator: the firmware behind a Unix socket with fault injection (QEMU or native).
add_library(weave_mcu_emulator src/emulator.cpp)
add_library(weave::mcu_emulator ALIAS weave_mcu_emulator)
target_include_directories(weave_mcu_emulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_mcu_emulator PUBLIC weave::firmware_core weave::protocol Threads::Threads PRIVATE weave::diag)
weave_warnings(weave_mcu_emulator)
