# weave::hal: one interface per machine capability, the shared interlock model, the backend registry and the simulator.
add_library(weave_hal
  src/types.cpp
  src/motion.cpp
  src/state.cpp
  src/profile.cpp
  src/backends.cpp
  src/sim/sim.cpp
)
add_library(weave::hal ALIAS weave_hal)
weave_public_headers(weave_hal ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_hal PUBLIC weave::diag fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
weave_warnings(weave_hal)

# The MCU backend has its own target; the registry (backends.cpp) opens it.
add_subdirectory(mcu)
target_link_libraries(weave_hal PRIVATE weave_hal_mcu)
if(WEAVE_WITH_GPIO)
  add_subdirectory(gpio)
  target_link_libraries(weave_hal PRIVATE weave::hal_gpio)
  target_compile_definitions(weave_hal PRIVATE WEAVE_WITH_GPIO=1)
endif()
