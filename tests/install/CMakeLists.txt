# tests/install: weave run from an installed prefix and from the extracted .deb, away from the build tree.
# The firmware part runs unless the images were turned off; a missing toolchain or QEMU fails it (MISSING).
set(have_firmware OFF)
find_program(WEAVE_QEMU_SYSTEM_ARM qemu-system-arm)
if(WEAVE_QEMU_IMAGE AND WEAVE_QEMU_SYSTEM_ARM)
  set(have_firmware ON)
elseif(WEAVE_FIRMWARE_IMAGES)
  set(have_firmware MISSING)
endif()
set(python "")
if(WEAVE_PYTHON)
  set(python ${Python_EXECUTABLE})
endif()
add_test(NAME "install: an installed prefix, moved, runs from an unrelated folder without the build tree"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_tree.sh install ${PROJECT_BINARY_DIR} ${have_firmware} ${python})
# The exported targets do not carry the sanitizer flags (add_compile_options): the consumer of a
# sanitized build gets them here.
set(consumer_flags "")
if(WEAVE_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME "install: a CMake project finds the installed package and compiles a recipe in-process as the CLI does"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer.sh ${PROJECT_BINARY_DIR} "${consumer_flags}")
add_test(NAME "install: the .deb, extracted with dpkg-deb -x, runs from an unrelated folder without the build tree"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_tree.sh deb ${PROJECT_BINARY_DIR} ${have_firmware} ${python})
