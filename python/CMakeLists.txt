# weave's Python module (`import weave`): a thin pybind11 layer over the libraries (not over the CLI), installed
# under the interpreter's dist-packages; built when pybind11 and NumPy are found (WEAVE_PYTHON, top level).
pybind11_add_module(weave_python src/module.cpp)
set_target_properties(weave_python PROPERTIES OUTPUT_NAME weave LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(weave_python PRIVATE weave::lang weave::pipeline weave::wcode weave::runtime weave::hal
                      Python::NumPy nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(weave_python PRIVATE WEAVE_VERSION="${PROJECT_VERSION}")
weave_warnings(weave_python)

# dist-packages of Debian's python3 under the install prefix (/usr/lib/python3/dist-packages in the .deb).
set(WEAVE_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "where the Python module installs, relative to the prefix")
install(TARGETS weave_python LIBRARY DESTINATION ${WEAVE_PYTHON_INSTALL_DIR})
