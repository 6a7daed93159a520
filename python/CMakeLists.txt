# The Python package `vservo` (pybind11, Debian's pybind11-dev): built into
# build/python/vservo/ (import it with PYTHONPATH=build/python) when pybind11 is there
# (scripts/setup.sh --all installs it); the program does not need it.
# Debian's interpreter, where python3-numpy and python3-pandas are (not one earlier on PATH).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT (Python3_FOUND AND pybind11_FOUND))
  message(STATUS "vservo Python package: not built (needs pybind11-dev and python3-dev)")
  return()
endif()

pybind11_add_module(_vservo MODULE src/module.cpp)
target_link_libraries(_vservo PRIVATE vservo::io)
set(pkg ${CMAKE_BINARY_DIR}/python/vservo)
set_target_properties(_vservo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg})
# The pure-Python part beside the module (the package and its subpackages vservo.plot,
# vservo.report and vservo.analysis),
# copied whenever a file of it changes (`cmake --build build` after an edit is enough).
file(GLOB VSERVO_PY CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vservo/*.py)
file(GLOB VSERVO_PLOT_PY CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vservo/plot/*.py)
file(GLOB VSERVO_REPORT_PY CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vservo/report/*.py)
file(GLOB VSERVO_ANALYSIS_PY CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vservo/analysis/*.py)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/vservo_py.stamp
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${pkg}/plot ${pkg}/report ${pkg}/analysis
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${VSERVO_PY} ${pkg}/
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${VSERVO_PLOT_PY} ${pkg}/plot/
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${VSERVO_REPORT_PY} ${pkg}/report/
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${VSERVO_ANALYSIS_PY} ${pkg}/analysis/
                   COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/vservo_py.stamp
                   DEPENDS ${VSERVO_PY} ${VSERVO_PLOT_PY} ${VSERVO_REPORT_PY} ${VSERVO_ANALYSIS_PY}
                   COMMENT "Copying the vservo Python package into ${pkg}")
add_custom_target(vservo_python ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/vservo_py.stamp)
add_dependencies(_vservo vservo_python)

if(BUILD_TESTING)
  add_test(NAME python_package
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_package PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VSERVO_SIM=$<TARGET_FILE:vservo-sim>;VSERVO_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
