# weave::predict: shape prediction from the W-code alone, laid on the target form (CGAL only in closest_points.cpp).
find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
add_library(weave_predict
  src/fabric.cpp
  src/coarse.cpp
  src/closest_points.cpp
  src/triangle_walk.cpp
  src/lay_fabric.cpp
  src/supernodal_factor.cpp
  src/predict.cpp)
add_library(weave::predict ALIAS weave_predict)
weave_public_headers(weave_predict ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_predict PUBLIC weave::wcode weave::geom weave::diag Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE CGAL::CGAL TBB::tbb fmt::fmt weave_metis)
weave_warnings(weave_predict)
