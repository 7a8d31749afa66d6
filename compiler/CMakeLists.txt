# weave::compiler and its parts: weave::wcode (maps and W-code, light), weave::geom (CGAL, heavy), weave::exports (WIF, jacquard, page).
add_subdirectory(wcode)
add_subdirectory(geom)
add_subdirectory(passes)
add_subdirectory(exports)
add_subdirectory(predict)
add_subdirectory(pipeline)
