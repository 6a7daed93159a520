cmake_minimum_required(VERSION 3.20)
project(vservo-sim VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Simulator for vision-based robot control")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The libraries also go into the Python module (a shared object): position-independent code,
# without semantic interposition so that calls inside a library still inline as before.
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Serial-chain robots (Orocos KDL) and their URDF descriptions (urdfdom; the URDF -> KDL
# conversion is io/robot_description.cpp's: Debian's kdl_parser links ROS 1, docs/robots.md).
find_package(orocos_kdl REQUIRED)  # target orocos-kdl
find_package(urdfdom REQUIRED)     # targets urdfdom::urdfdom_model, ...

add_library(vservo_warnings INTERFACE)
target_compile_options(vservo_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

# The engine: model, stages, step. No YAML, no files, no printing.
add_library(vservo_sim
  sim/kinematics.cpp sim/dynamics.cpp sim/camera.cpp sim/measurement.cpp
  sim/trajectory.cpp sim/controller.cpp sim/integrator.cpp sim/simulation.cpp sim/metrics.cpp
  sim/errors.cpp sim/fault_tolerance.cpp sim/robot/scara.cpp sim/robot/kdl_chain.cpp
  sim/camera/pinhole.cpp sim/camera/pinhole_model.cpp sim/camera/orthographic.cpp
  sim/scene/features.cpp sim/vision/feature_vision.cpp sim/vs/features.cpp
  sim/estimators/puma_lines_vision.cpp sim/estimators/puma_lines.cpp
  sim/robot/free_body.cpp
  sim/control/inner_loop.cpp sim/control/joint_velocity.cpp sim/control/cartesian_velocity.cpp
  sim/control/visual_servo.cpp sim/vs/pose.cpp sim/control/twist.cpp
  sim/skills/stereo.cpp sim/skills/skill.cpp sim/skills/point_to_point.cpp
  sim/skills/point_to_line.cpp sim/skills/line_to_point.cpp sim/control/stereo_skill.cpp
  sim/robot/kinematic_arm.cpp sim/estimators/rays.cpp sim/vision/tracker.cpp
  sim/grasp/objects.cpp sim/grasp/world.cpp sim/control/phases.cpp
  sim/control/phases/center.cpp sim/control/phases/lateral.cpp sim/control/phases/approach.cpp
  sim/control/phases/move.cpp sim/control/phases/gripper.cpp)
add_library(vservo::sim ALIAS vservo_sim)
# Installed, the headers keep their paths under include/vservo/ (cmake/VservoInstall.cmake).
target_include_directories(vservo_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(vservo_sim PUBLIC Eigen3::Eigen ${orocos_kdl_LIBRARIES}
                      PRIVATE $<BUILD_INTERFACE:vservo_warnings>)
# The engine never reads errno: let the compiler inline sqrt and friends. GCC's -O3 loop
# distribution splits each short per-joint loop into a loop per statement, each vectorised
# behind alias checks: at three joints that made the metrics update 7x longer (measured).
target_compile_options(vservo_sim PRIVATE -fno-math-errno
                       $<$<CXX_COMPILER_ID:GNU>:-fno-tree-loop-distribution>)

# Synthetic camera images and the measurement of the marks from their pixels (OpenCV).
add_subdirectory(vision)

# The boundary: scenario files in, CSV and JSON out.
set(VSERVO_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(io/version.hpp.in ${VSERVO_GENERATED}/io/version.hpp @ONLY)
# The git commit, looked up at every build (io/version.hpp: git_commit()); only its own small
# source file is rewritten when it changes.
find_package(Git QUIET)
set(VSERVO_GIT_COMMIT_CMD ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
    -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -DOUTPUT=${VSERVO_GENERATED}/io/git_commit.cpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/VservoGitCommit.cmake)
execute_process(COMMAND ${VSERVO_GIT_COMMIT_CMD})
add_custom_target(vservo_git_commit COMMAND ${VSERVO_GIT_COMMIT_CMD}
                  BYPRODUCTS ${VSERVO_GENERATED}/io/git_commit.cpp VERBATIM)
add_library(vservo_io io/config_tree.cpp io/scenario.cpp io/csv_writer.cpp io/atomic_file.cpp
            io/trace_writer.cpp io/sidecar.cpp io/sweep.cpp io/video.cpp
            io/process.cpp io/metric_table.cpp io/robot_description.cpp
            io/decode/control.cpp io/decode/cameras.cpp io/decode/servo.cpp io/decode/skills.cpp io/decode/grasp.cpp ${VSERVO_GENERATED}/io/git_commit.cpp)
add_library(vservo::io ALIAS vservo_io)
add_dependencies(vservo_io vservo_git_commit)
target_include_directories(vservo_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${VSERVO_GENERATED}>)
find_package(Threads REQUIRED)
target_link_libraries(vservo_io PUBLIC vservo::sim vservo::vision nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE yaml-cpp urdfdom::urdfdom_model $<BUILD_INTERFACE:vservo_warnings>)
# HDF5 traces (io/hdf5_writer.cpp) where libhdf5-dev is installed (scripts/setup.sh --all).
# Debian's serial flavour, found directly (CMake's FindHDF5 needs a C project).
find_path(VSERVO_HDF5_INCLUDE hdf5.h PATH_SUFFIXES hdf5/serial)
find_library(VSERVO_HDF5_LIBRARY NAMES hdf5_serial hdf5)
if(VSERVO_HDF5_INCLUDE AND VSERVO_HDF5_LIBRARY)
  set(VSERVO_WITH_HDF5 ON)
  target_sources(vservo_io PRIVATE io/hdf5_writer.cpp)
  target_include_directories(vservo_io PRIVATE ${VSERVO_HDF5_INCLUDE})
  find_package(ZLIB REQUIRED)  # the chunks are deflated on the encoding threads
  target_link_libraries(vservo_io PRIVATE ${VSERVO_HDF5_LIBRARY} ZLIB::ZLIB)
else()
  set(VSERVO_WITH_HDF5 OFF)
  target_sources(vservo_io PRIVATE io/hdf5_absent.cpp)
endif()

add_executable(vservo-sim app/main.cpp)
target_link_libraries(vservo-sim PRIVATE vservo::io CLI11::CLI11 vservo_warnings)

include(CTest)

# The Python package (python/): needs pybind11-dev, which scripts/setup.sh --all installs.
add_subdirectory(python)

# The man page (help2man) and the bash completion.
add_subdirectory(share)

# cmake --install: the program, the libraries with their headers and CMake package, the Python
# package, the man page and the completion.
include(cmake/VservoInstall.cmake)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(vservo-bench bench/bench_sim.cpp)
  target_link_libraries(vservo-bench PRIVATE vservo::io benchmark::benchmark vservo_warnings)
  # ViSP's own servo loop beside ours (BM_VispIbvs4PointsIteration) where ViSP is installed
  # (scripts/setup.sh --all): the benchmark and the tests link it, never the simulator. In a
  # C++17 object library, since ViSP 3.5's headers are not C++20.
  include(cmake/VservoVisp.cmake)
  if(VSERVO_VISP_FOUND)
    add_library(vservo_bench_visp OBJECT bench/bench_visp.cpp)
    set_target_properties(vservo_bench_visp PROPERTIES CXX_STANDARD 17)
    target_include_directories(vservo_bench_visp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(vservo_bench_visp PRIVATE vservo_visp benchmark::benchmark vservo_warnings)
    target_link_libraries(vservo-bench PRIVATE vservo_bench_visp vservo_visp)
    target_compile_definitions(vservo-bench PRIVATE VSERVO_WITH_VISP)
  else()
    message(STATUS "ViSP not found (libvisp-vs-dev libvisp-robot-dev): vservo-bench without "
            "BM_VispIbvs4PointsIteration")
  endif()
endif()

# The tests last: the install test needs the Python package and the man page targets.
if(BUILD_TESTING)
  add_subdirectory(test)
  add_subdirectory(test/fuzz)
endif()
