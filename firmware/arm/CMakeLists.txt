# The ARM firmware images, built with Debian's gcc-arm-none-eabi as a sub-build with its own
# toolchain, only when that compiler is installed (the host build never needs it).
option(WEAVE_FIRMWARE_IMAGES "Build the ARM firmware images (needs arm-none-eabi-gcc)" ON)
find_program(WEAVE_ARM_GCC arm-none-eabi-g++)
if(NOT WEAVE_FIRMWARE_IMAGES OR NOT WEAVE_ARM_GCC)
  unset(WEAVE_QEMU_IMAGE CACHE)
  message(STATUS "arm-none-eabi-g++ not found or WEAVE_FIRMWARE_IMAGES=OFF: the firmware images (boards qemu, f103) are not built; "
                 "`weave mcu-emulator --native` still works (scripts/bootstrap installs gcc-arm-none-eabi)")
  return()
endif()
include(ExternalProject)
set(WEAVE_FIRMWARE_DIR ${CMAKE_CURRENT_BINARY_DIR}/image)
ExternalProject_Add(firmware_images
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/image
  BINARY_DIR ${WEAVE_FIRMWARE_DIR}
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/toolchain-arm-none-eabi.cmake
             -DCMAKE_BUILD_TYPE=MinSizeRel
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${WEAVE_FIRMWARE_DIR}/weave-fw-qemu.elf ${WEAVE_FIRMWARE_DIR}/weave-fw-f103.elf)
add_dependencies(weave_mcu_emulator firmware_images)
target_compile_definitions(weave_mcu_emulator PRIVATE WEAVE_FIRMWARE_BUILD_DIR="${WEAVE_FIRMWARE_DIR}")
set(WEAVE_QEMU_IMAGE ${WEAVE_FIRMWARE_DIR}/weave-fw-qemu.elf CACHE INTERNAL "the qemu board image")
install(FILES ${WEAVE_FIRMWARE_DIR}/weave-fw-qemu.elf ${WEAVE_FIRMWARE_DIR}/weave-fw-f103.elf
        DESTINATION ${CMAKE_INSTALL_DATADIR}/weave/firmware)
