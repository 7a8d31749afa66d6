# weave::hal_gpio: the GPIO bench-rig backend (libgpiod 1.6 C++ bindings) and its virtual chip that writes a VCD trace.
pkg_check_modules(LIBGPIODCXX REQUIRED IMPORTED_TARGET libgpiodcxx)
add_library(weave_hal_gpio
  src/pin_map.cpp
  src/gpiod_chip.cpp
  src/virtual_chip.cpp
  src/rig.cpp
)
add_library(weave::hal_gpio ALIAS weave_hal_gpio)
weave_public_headers(weave_hal_gpio ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The backend implements weave::hal's interfaces; weave::hal's registry (backends.cpp) opens it,
# so the two static libraries reference each other (CMake repeats them on the link line).
target_link_libraries(weave_hal_gpio PUBLIC weave::hal PRIVATE PkgConfig::LIBGPIODCXX fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
weave_warnings(weave_hal_gpio)
