# Unit tests of the engine (Catch2 v2). Every test_*.cpp in this directory is part of the
# one executable: to add a test file, create it here (the glob re-runs at build time).
find_package(Catch2 2 REQUIRED)

file(GLOB VSERVO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)

add_executable(vservo-tests ${VSERVO_TEST_SOURCES})
target_link_libraries(vservo-tests PRIVATE vservo::sim vservo::vision Catch2::Catch2)
if(TARGET vservo_io)
  target_link_libraries(vservo-tests PRIVATE vservo::io)
endif()
if(TARGET vservo_warnings)
  target_link_libraries(vservo-tests PRIVATE vservo_warnings)
endif()

include(Catch)
# --warn NoTests: a name ctest cannot pass whole (a ';' splits it, as CMake lists do) matches no
# test case and fails, instead of passing with nothing run.
catch_discover_tests(vservo-tests EXTRA_ARGS --warn NoTests)

# Closed-loop tests read the shipped scenarios.
target_compile_definitions(vservo-tests PRIVATE VSERVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The binary itself, end to end.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:vservo-sim>
         ${PROJECT_SOURCE_DIR})

# The Python scripts import without side effects, and say so in one line without matplotlib.
add_test(NAME python_scripts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_python_scripts.sh
         ${PROJECT_SOURCE_DIR})

# Every script answers -h and --help.
add_test(NAME scripts_help COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts_help.sh ${PROJECT_SOURCE_DIR})

# The shipped scenarios' traces and metrics, byte for byte.
add_test(NAME thesis_checksums COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/thesis_checksums.sh
         $<TARGET_FILE:vservo-sim> ${PROJECT_SOURCE_DIR})

# The git commit in --version, the sidecar and the sweep manifest, and how it is found.
add_test(NAME version_commit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/version_test.sh
         $<TARGET_FILE:vservo-sim> ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND})

# The bash completion offers the subcommands and options --help lists.
add_test(NAME completion COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh
         $<TARGET_FILE:vservo-sim> ${PROJECT_SOURCE_DIR})

# cmake --install into a temporary prefix and a consumer project built against it (about 15 s:
# one source file). Label `install`: ctest -L install.
set(install_test_python "")
if(TARGET _vservo)
  set(install_test_python ${Python3_EXECUTABLE} ${VSERVO_INSTALL_PYTHONDIR})
endif()
add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER}
         "${CMAKE_CXX_FLAGS}" "${CMAKE_BUILD_TYPE}" $<IF:$<BOOL:${VSERVO_HELP2MAN}>,1,0>
         ${install_test_python})
set_tests_properties(install_consumer PROPERTIES LABELS install)

# ViSP's four-point servo (test/visp/), an independent implementation of the classical IBVS and
# PBVS to compare the simulator's kinematic laws with, where ViSP is installed (scripts/setup.sh
# --all; the simulator itself never links it). C++17: ViSP 3.5's headers are not C++20.
# Debian's interpreter runs the comparison, where python3-pandas is.
find_program(VSERVO_PYTHON3 python3 HINTS /usr/bin)
include(${PROJECT_SOURCE_DIR}/cmake/VservoVisp.cmake)
if(VSERVO_VISP_FOUND)
  add_executable(vservo-visp-reference visp/visp_reference.cpp)
  set_target_properties(vservo-visp-reference PROPERTIES CXX_STANDARD 17)
  target_link_libraries(vservo-visp-reference PRIVATE vservo_visp)
  if(TARGET vservo_warnings)
    target_link_libraries(vservo-visp-reference PRIVATE vservo_warnings)
  endif()
  # Skipped (77) until scenarios/vs/ibvs_4points.yaml exists.
  add_test(NAME visp_ibvs_trajectory COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/visp_test.sh
           $<TARGET_FILE:vservo-sim> $<TARGET_FILE:vservo-visp-reference> ${PROJECT_SOURCE_DIR}
           ${VSERVO_PYTHON3})
  set_tests_properties(visp_ibvs_trajectory PROPERTIES SKIP_RETURN_CODE 77)
else()
  message(STATUS "ViSP not found (libvisp-vs-dev libvisp-robot-dev): no vservo-visp-reference, "
          "no visp_ibvs_trajectory test")
endif()
# The comparison script itself, on synthetic traces (no ViSP needed).
add_test(NAME visp_compare_selftest COMMAND ${VSERVO_PYTHON3}
         ${CMAKE_CURRENT_SOURCE_DIR}/visp_compare_selftest.py ${CMAKE_CURRENT_SOURCE_DIR}/visp_compare.py)

# The conformance matrix (test/conformance/matrix.py): every shipped scenario through every path
# a user has (run, replays, HDF5, videos and stills, Python, plots, sweeps), the list of
# scenarios read when it runs. Needs ffmpeg and Debian's python3-pandas (scripts/setup.sh --all);
# without the Python package (the sanitized build) its Python paths are skipped.
add_test(NAME conformance COMMAND ${VSERVO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/conformance/matrix.py
         --sim $<TARGET_FILE:vservo-sim> --src ${PROJECT_SOURCE_DIR})
set_tests_properties(conformance PROPERTIES LABELS conformance
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
