# METIS (Debian libmetis-dev, which ships no pkg-config or CMake file) as the imported target weave_metis:
# the nested-dissection ordering of the shape prediction's sparse factor (compiler/predict/src/lay_fabric.cpp).
# Included by the top-level CMakeLists.txt and by the installed weaveConfig.cmake (weave::predict is static).
if(NOT TARGET weave_metis)
  find_path(WEAVE_METIS_INCLUDE_DIR metis.h)
  find_library(WEAVE_METIS_LIBRARY metis)
  if(NOT WEAVE_METIS_INCLUDE_DIR OR NOT WEAVE_METIS_LIBRARY)
    message(FATAL_ERROR "METIS not found (metis.h and libmetis): install Debian's libmetis-dev (scripts/bootstrap does)")
  endif()
  add_library(weave_metis UNKNOWN IMPORTED)
  set_target_properties(weave_metis PROPERTIES IMPORTED_LOCATION "${WEAVE_METIS_LIBRARY}"
                                               INTERFACE_INCLUDE_DIRECTORIES "${WEAVE_METIS_INCLUDE_DIR}")
endif()
