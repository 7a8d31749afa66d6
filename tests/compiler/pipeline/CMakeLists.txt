# tests/compiler/pipeline: the compile pipeline's stages (the whole of `weave compile` is tested in tests/lang).
weave_test(test_pipeline
  SOURCES fit_test.cpp weft_length_test.cpp fidelity_test.cpp prediction_test.cpp
  LIBS weave::pipeline weave::geom weave::lang weave::compiler weave::hal)
