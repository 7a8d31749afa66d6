# tests/compiler/passes: tests of compiler/passes (analytic warps; meshes once the geometry passes exist).
weave_test(test_passes
  SOURCES test_analytic_surfaces.cpp
  LIBS weave::compiler)
