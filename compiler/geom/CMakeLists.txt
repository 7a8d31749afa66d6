# weave::geom: the geometry passes from a surface to warp isocurves (CGAL only inside a few .cpp files).
find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
add_library(weave_geom
  src/topology.cpp
  src/read_mesh_file.cpp
  src/read_text_mesh.cpp
  src/read_ply_stl.cpp
  src/parametric_surface.cpp
  src/repair_mesh.cpp
  src/check_surface.cpp
  src/remesh_surface.cpp
  src/cut_source.cpp
  src/geodesic_distance.cpp
  src/interior_extrema.cpp
  src/cut_dart.cpp
  src/explicit_darts.cpp
  src/auto_darts.cpp
  src/isocurves.cpp
  src/write_debug.cpp
  src/exact_geodesic_distance.cpp
  src/pass_runner.cpp
  src/warp_curves.cpp
  src/choose_source.cpp)
add_library(weave::geom ALIAS weave_geom)
weave_public_headers(weave_geom ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_geom PUBLIC weave::diag weave::recipe Eigen3::Eigen PRIVATE CGAL::CGAL TBB::tbb fmt::fmt)
weave_warnings(weave_geom)
# The march uses no CGAL: compiled without CGAL's -frounding-math (which forbids only what the default
# rounding mode allows: the same bits) and with sqrt inlined without its errno fallback (errno unread).
set_source_files_properties(src/geodesic_distance.cpp PROPERTIES COMPILE_OPTIONS "-fno-rounding-math;-fno-math-errno")
