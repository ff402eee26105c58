# The `pvcast` Python module (pybind11) for Debian's /usr/bin/python3, the interpreter ParaView's Python uses too
# (a pyenv python3 earlier on PATH is not the one to build against). Without pybind11 it is left out, and the
# `python` tests report skipped.
set(PVCAST_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python the pvcast module is built for")
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${PVCAST_PYTHON})
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pvcast: pybind11 not found, the Python module is not built")
  return()
endif()
file(GLOB PV_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(pvcast_python ${PV_PYTHON_SOURCES})
set_target_properties(pvcast_python PROPERTIES OUTPUT_NAME pvcast LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_options(pvcast_python PRIVATE ${PV_WARNINGS})
# The layers' symbols stay inside the module, so it can share a process with the ParaView plugin's copy.
target_link_options(pvcast_python PRIVATE -Wl,--exclude-libs,ALL)
target_link_libraries(pvcast_python PRIVATE pvfront_python)
set(PVCAST_PYTHON_BUILT ON PARENT_SCOPE)
