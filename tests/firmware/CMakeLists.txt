# tests/firmware: the protocol, the firmware core, the mcu backend against the native firmware, and the end-to-end runs under QEMU.
weave_test(test_firmware
  SOURCES protocol_test.cpp core_test.cpp mcu_backend_test.cpp mcu_recovery_test.cpp qemu_test.cpp qemu_recovery_test.cpp
  LIBS weave::firmware_core weave::mcu_emulator weave::hal_mcu weave::runtime weave::hal nlohmann_json::nlohmann_json)
target_include_directories(test_firmware PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
if(WEAVE_QEMU_IMAGE)
  target_compile_definitions(test_firmware PRIVATE WEAVE_QEMU_IMAGE="${WEAVE_QEMU_IMAGE}")
endif()
