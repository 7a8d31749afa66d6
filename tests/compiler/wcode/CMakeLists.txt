# tests/compiler/wcode: tests of compiler/wcode (weave::wcode), plus end-to-end runs of `weave knit2wcode` and `weave check`.
weave_test(test_wcode
  SOURCES
    cli_test.cpp
    golden_test.cpp
    knit_rules_test.cpp
    knit_text_test.cpp
    map_image_test.cpp
    property_test.cpp
    wcode_test.cpp
    weaving_map_test.cpp
  LIBS weave::wcode PNG::PNG
)
# The raster behind the pictures is internal to weave::wcode: its encoding is tested directly.
target_include_directories(test_wcode PRIVATE ${PROJECT_SOURCE_DIR}/compiler/wcode/src)
