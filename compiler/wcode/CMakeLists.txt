# weave::wcode: knitting map, weaving map (Sec. 4.2 Steps 1-5), W-code IR, reader, writer, validator, pictures.
add_library(weave_wcode
  src/knit_rules.cpp
  src/knit_text.cpp
  src/make_program.cpp
  src/program.cpp
  src/map_image.cpp
  src/lengths_plot.cpp
  src/png_raster.cpp
  src/raster_text.cpp
  src/strain_plot.cpp
  src/wcode_reader.cpp
  src/wcode_structure.cpp
  src/wcode_writer.cpp
  src/weaving_map.cpp
)
add_library(weave::wcode ALIAS weave_wcode)
weave_public_headers(weave_wcode ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The pictures' image data is compressed by libdeflate (Debian libdeflate-dev) in one call.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
target_link_libraries(weave_wcode PUBLIC weave::diag fmt::fmt PRIVATE PkgConfig::LIBDEFLATE)
weave_warnings(weave_wcode)
