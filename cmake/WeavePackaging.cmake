# `make package`: CPack's DEB generator makes weave_<version>_amd64.deb from the install rules, its
# dependencies computed by dpkg-shlibdeps, with a copyright file that keeps the meshes' GPL note.

# The note is copied from examples/meshes/README.md (one source), as DEP-5 continuation lines.
file(READ ${PROJECT_SOURCE_DIR}/examples/meshes/README.md meshes_readme)
string(REGEX MATCH "From the public repository[^\n]*\n[^\n]*Keep this note with any copy\\." meshes_note "${meshes_readme}")
if(NOT meshes_note)
  message(FATAL_ERROR "examples/meshes/README.md lost its licence note; packaging/copyright.in needs it")
endif()
string(REPLACE "\n" "\n " WEAVE_MESHES_NOTE " ${meshes_note}")
configure_file(${PROJECT_SOURCE_DIR}/packaging/copyright.in ${PROJECT_BINARY_DIR}/package/copyright @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/package/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME weave)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "compiler, runtime and machine interface for 3D surface weaving")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "weave compiles .weave recipes and knitting charts into W-code for a computer-controlled 3D surface weaving\n"
  "machine (Chen et al.), dry-runs it on a simulator and drives the machine over its MCU link or a GPIO bench\n"
  "rig. With the standard library, the firmware images, man pages, bash completion, and the static libraries\n"
  "with their CMake package (find_package(weave); building against it needs the Suggests).\n")
set(CPACK_PACKAGE_CONTACT "weave maintainers <weave@invalid>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # weave_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "man-db, bash-completion, qemu-system-arm, python3, python3-numpy")
# What a program built against the CMake package needs (weaveConfig.cmake finds them).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libfmt-dev, libeigen3-dev, libcgal-dev, libtbb-dev, tao-pegtl-dev, nlohmann-json3-dev, libdeflate-dev, libmetis-dev, libedit-dev, libgpiod-dev, pkg-config")
include(CPack)
