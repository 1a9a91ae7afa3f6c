# The `wildocc` Python module (issue 40, docs/python.md): pybind11 over core,
# built into build/python/wildocc/ (PYTHONPATH=build/python) and packaged as
# python3-wildocc. Debian's python3 (its numpy, python3-torch) is the one it
# is for: another python3 first on PATH (pyenv) is not taken.
if(NOT EXISTS /usr/lib/cmake/pybind11/pybind11Config.cmake AND NOT pybind11_DIR)
  message(STATUS "pybind11 not found: the wildocc Python module is left out; install pybind11-dev")
  return()
endif()
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)  # CMake's FindPython, with the interpreter above
find_package(pybind11 CONFIG REQUIRED)
set(WILDOCC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/wildocc)
pybind11_add_module(wildocc_python MODULE module.cpp bindings.h bind_grids.cpp bind_sequence.cpp bind_eval.cpp
  bind_generate.cpp bind_dataset.cpp)
set_target_properties(wildocc_python PROPERTIES OUTPUT_NAME _wildocc LIBRARY_OUTPUT_DIRECTORY ${WILDOCC_PYTHON_DIR})
target_link_libraries(wildocc_python PRIVATE wildocc_core wildocc_offocc_data)
# The pure-Python part, copied beside the extension at every build.
file(GLOB WILDOCC_PYTHON_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/wildocc/*.py)
foreach(source ${WILDOCC_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(TARGET wildocc_python POST_BUILD COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${WILDOCC_PYTHON_DIR}/${name})
endforeach()
set(WILDOCC_PYTHON_INSTALL_DIR lib/python3/dist-packages/wildocc)
install(TARGETS wildocc_python LIBRARY DESTINATION ${WILDOCC_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES ${WILDOCC_PYTHON_SOURCES} DESTINATION ${WILDOCC_PYTHON_INSTALL_DIR} COMPONENT python)
set(WILDOCC_HAVE_PYTHON ON PARENT_SCOPE)
