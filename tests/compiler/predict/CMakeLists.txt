# tests/compiler/predict: the shape prediction (fabric model, solver, figures, warnings) and `weave predict`.
find_package(TBB REQUIRED)
weave_test(test_predict
  SOURCES predict_test.cpp coarse_test.cpp predict_cli_test.cpp closest_points_test.cpp supernodal_factor_test.cpp
  LIBS weave::predict weave::pipeline weave::lang nlohmann_json::nlohmann_json TBB::tbb)
