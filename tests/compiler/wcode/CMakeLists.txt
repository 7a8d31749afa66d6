# tests/compiler/wcode: tests of compiler/wcode (weave::wcode), plus end-to-end runs of `weave knit2wcode` and `weave check`.
weave_test(test_wcode
  SOURCES
    golden_test.cpp
  LIBS weave::wcode
)
