# tests/compiler/geom: tests of compiler/geom (analytic surfaces, exact-geodesic oracle, bad meshes).
weave_test(test_geom
  SOURCES test_surface_input.cpp test_field.cpp test_field_paper.cpp test_warp_curves.cpp mesh_readers_test.cpp
    test_choose_source.cpp
  LIBS weave::geom weave::diag fmt::fmt)

# Measurement tool for docs/geometry.md (not part of the test run).
add_executable(geom_measure measure_geodesics.cpp)
target_link_libraries(geom_measure PRIVATE weave::geom fmt::fmt)
