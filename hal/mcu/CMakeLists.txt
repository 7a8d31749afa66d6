# weave::hal_mcu: the MCU backend (framed serial link to the firmware).
add_library(weave_hal_mcu src/mcu.cpp src/link.cpp)
add_library(weave::hal_mcu ALIAS weave_hal_mcu)
weave_public_headers(weave_hal_mcu ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_hal_mcu PUBLIC weave_hal weave::protocol PRIVATE fmt::fmt)
weave_warnings(weave_hal_mcu)
