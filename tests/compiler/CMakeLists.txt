# Tests of weave::compiler and its parts.
add_subdirectory(wcode)
add_subdirectory(geom)
add_subdirectory(passes)
add_subdirectory(exports)
add_subdirectory(pipeline)
add_subdirectory(predict)
