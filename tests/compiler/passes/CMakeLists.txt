# tests/compiler/passes: tests of compiler/passes (analytic warps; meshes once the geometry passes exist).
find_package(TBB REQUIRED)  # the auto source test runs one compile on one core
weave_test(test_passes
  SOURCES
    test_sample_warps.cpp
    test_link_strips.cpp
    test_build_knit_map.cpp
    test_length_control.cpp
    test_weave_from_mesh.cpp
    test_pipeline.cpp
    test_analytic_surfaces.cpp
    test_mesh_surfaces.cpp
    test_table1.cpp
    test_robustness.cpp
    test_auto_source.cpp
  LIBS weave::compiler TBB::tbb)
