# The Python module `frond` (pybind11 and numpy from Debian) over frond::motion. Built when
# pybind11 is found (tools/setup installs it); the Debian interpreter, /usr/bin/python3, is the
# one it is built for unless Python_EXECUTABLE says otherwise, since its numpy and pytest are
# the Debian packages. Installed into the prefix's Python path (docs/embedding.md).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(STATUS "frond: pybind11 or Python's headers not found; the Python module is not built")
  return()
endif()
pybind11_add_module(frond_python MODULE frond_module.cpp)
set_target_properties(frond_python PROPERTIES OUTPUT_NAME frond LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(frond_python PRIVATE frond::motion frond_warnings)
# Installed in PREFIX/lib/python3/dist-packages, the module finds libfrond_motion in PREFIX/lib.
set_target_properties(frond_python PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
set(FROND_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "Where cmake --install puts the Python module, under the prefix")
install(TARGETS frond_python LIBRARY DESTINATION ${FROND_PYTHON_DIR} COMPONENT python)
set(FROND_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(FROND_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)  # what tests/python runs pytest with
