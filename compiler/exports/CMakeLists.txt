# weave::exports: WIF 1.1, the jacquard image and the piece's HTML page, from a W-code program.
# three.js and its OrbitControls come from Debian's libjs-three and are built into the library.
find_file(WEAVE_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH REQUIRED)
find_file(WEAVE_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls
          NO_DEFAULT_PATH REQUIRED)
get_filename_component(WEAVE_THREE_JS_REAL "${WEAVE_THREE_JS}" REALPATH)
set(WEAVE_PAGE_JS ${CMAKE_CURRENT_SOURCE_DIR}/src/page.js)

find_package(TBB REQUIRED)
add_library(weave_exports
  src/draft.cpp
  src/exports.cpp
  src/jacquard.cpp
  src/page.cpp
  src/scripts.cpp
  src/wif.cpp
)
add_library(weave::exports ALIAS weave_exports)
weave_public_headers(weave_exports ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_exports PUBLIC weave::wcode nlohmann_json::nlohmann_json PRIVATE fmt::fmt TBB::tbb)
target_compile_definitions(weave_exports PRIVATE WEAVE_VERSION="${PROJECT_VERSION}")
set_source_files_properties(src/scripts.cpp PROPERTIES
  OBJECT_DEPENDS "${WEAVE_THREE_JS_REAL};${WEAVE_ORBIT_CONTROLS_JS};${WEAVE_PAGE_JS}"
  COMPILE_DEFINITIONS "WEAVE_THREE_JS=\"${WEAVE_THREE_JS_REAL}\";WEAVE_ORBIT_CONTROLS_JS=\"${WEAVE_ORBIT_CONTROLS_JS}\";WEAVE_PAGE_JS=\"${WEAVE_PAGE_JS}\""
  SKIP_PRECOMPILE_HEADERS ON)
weave_warnings(weave_exports)
