# tests/compiler/pipeline: the compile pipeline's stages (the whole of `weave compile` is tested in tests/lang).
find_package(TBB REQUIRED)  # the warm-up test makes a parallel call after it
weave_test(test_pipeline
  SOURCES fit_test.cpp weft_length_test.cpp fidelity_test.cpp prediction_test.cpp scheduler_warm_up_test.cpp
  LIBS weave::pipeline weave::geom weave::lang weave::compiler weave::hal TBB::tbb)
