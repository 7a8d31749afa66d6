# weave::pipeline: `weave compile` as a library, in named stages (shape, fit to the machine, job info, report, outputs).
find_package(TBB REQUIRED)
add_library(weave_pipeline
  src/shape.cpp
  src/fit_to_machine.cpp
  src/job_info.cpp
  src/report.cpp
  src/compile.cpp
  src/piece_exports.cpp
  src/prediction.cpp
  src/scheduler_warm_up.cpp)
add_library(weave::pipeline ALIAS weave_pipeline)
weave_public_headers(weave_pipeline ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_pipeline PUBLIC weave::recipe weave::hal weave::compiler weave::wcode weave::geom weave::predict weave::exports nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt TBB::tbb)
weave_warnings(weave_pipeline)
