# The CMake package `find_package(weave CONFIG)`: the libraries' public headers (include/ of each target; the
# headers in src/ stay private), the static libraries as imported targets weave::<name>, a version file.

# weave_public_headers(TARGET DIR...): DIR (a folder holding weave/...) is TARGET's public include folder in
# the build tree; installed, the headers under DIR land in include/ and the target exports as weave::<name>.
function(weave_public_headers target)
  foreach(dir IN LISTS ARGN)
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${dir}>)
    install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
  endforeach()
  target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  string(REGEX REPLACE "^weave_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
endfunction()

# Installs the libraries a program needs to compile a recipe and run a job in-process, and the package files.
function(weave_install_package)
  set(libs weave_diag weave_recipe weave_lang weave_wcode weave_geom weave_predict weave_compiler weave_exports weave_pipeline
           weave_protocol weave_hal weave_hal_mcu weave_runtime)
  if(TARGET weave_hal_gpio)
    list(APPEND libs weave_hal_gpio)
  endif()
  install(TARGETS ${libs} EXPORT weaveTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set(WEAVE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/weave)
  install(EXPORT weaveTargets NAMESPACE weave:: DESTINATION ${WEAVE_CMAKE_DIR})
  include(CMakePackageConfigHelpers)
  set(WEAVE_WITH_GPIO_EXPORTED ${WEAVE_WITH_GPIO})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/weaveConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/package/weaveConfig.cmake
                                INSTALL_DESTINATION ${WEAVE_CMAKE_DIR}
                                PATH_VARS CMAKE_INSTALL_DATADIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/weaveConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/package/weaveConfig.cmake ${PROJECT_BINARY_DIR}/package/weaveConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/WeaveMetis.cmake
          DESTINATION ${WEAVE_CMAKE_DIR})
endfunction()
