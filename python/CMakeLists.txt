# The Python package `mcnn`: the extension module mcnn._mcnn (pybind11) and the pure-Python modules,
# assembled in ${MCNN_PYTHON_DIR}/mcnn so that PYTHONPATH=${MCNN_PYTHON_DIR} imports it from the build
# tree (the tests do). `pip install .` (setup.py) builds the same target and installs the same files.
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found (Debian: pybind11-dev python3-dev): the Python package is not built")
  return()
endif()

set(MCNN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE PATH "Where the importable mcnn package is assembled")
pybind11_add_module(mcnn_python MODULE
  src/module.cpp
  src/common.cpp
  src/learning.cpp
  src/cerebellum.cpp
  src/control.cpp
  src/plants.cpp
  src/experiments.cpp)
target_link_libraries(mcnn_python PRIVATE mcnn::mcnn $<BUILD_INTERFACE:mcnn_warnings>)
target_compile_definitions(mcnn_python PRIVATE MCNN_VERSION="${PROJECT_VERSION}")
# pybind11's own headers trip -Wshadow and -Wconversion; they are included as SYSTEM headers.
set_target_properties(mcnn_python PROPERTIES OUTPUT_NAME _mcnn LIBRARY_OUTPUT_DIRECTORY ${MCNN_PYTHON_DIR}/mcnn)

file(GLOB MCNN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mcnn/*.py ${CMAKE_CURRENT_SOURCE_DIR}/mcnn/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/mcnn/py.typed)
set(copied)
foreach(src ${MCNN_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${MCNN_PYTHON_DIR}/mcnn/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src}
                     ${MCNN_PYTHON_DIR}/mcnn/${name} DEPENDS ${src})
  list(APPEND copied ${MCNN_PYTHON_DIR}/mcnn/${name})
endforeach()
add_custom_target(mcnn_python_files ALL DEPENDS ${copied})
add_dependencies(mcnn_python mcnn_python_files)
# Type stubs from the built module (signatures and docstrings); an instrumented build cannot be imported
# by a plain interpreter, so the sanitizer build skips them.
# They are made again when the extension or any of the package's .py files changes.
if(NOT MCNN_SANITIZE)
  set(MCNN_STUBS_STAMP ${CMAKE_CURRENT_BINARY_DIR}/stubs.stamp)
  add_custom_command(OUTPUT ${MCNN_STUBS_STAMP}
                     COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/generate_stubs.py ${MCNN_PYTHON_DIR}
                     COMMAND ${CMAKE_COMMAND} -E touch ${MCNN_STUBS_STAMP}
                     DEPENDS mcnn_python ${copied} ${CMAKE_CURRENT_SOURCE_DIR}/generate_stubs.py
                     COMMENT "Type stubs of the mcnn package")
  add_custom_target(mcnn_python_stubs ALL DEPENDS ${MCNN_STUBS_STAMP})
endif()
set(MCNN_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
set(MCNN_PYTHON_BUILT ON PARENT_SCOPE)
