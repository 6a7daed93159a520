# ViSP 3.5 (visual servoing, robot simulator) as the imported target vservo_visp, for the tests'
# reference program (test/visp/) and the benchmark only: the simulator never links it.
# Sets VSERVO_VISP_FOUND.
#
# Debian ships VISPConfig.cmake (components visp_vs, visp_robot, ...) only in libvisp-dev, which
# pulls in every ViSP module (84 more packages); find_package(VISP) also fails hard on a partial
# install, since the config checks every module's library. libvisp-vs-dev and libvisp-robot-dev
# carry what is used here, found directly as cmake/VservoOpenCV.cmake does for OpenCV.
#
# ViSP 3.5's headers are not C++20 (template-ids as constructor names): its users compile as
# C++17 (set CXX_STANDARD 17 on them).
set(VSERVO_VISP_FOUND TRUE)
if(NOT TARGET vservo_visp)
  find_path(VSERVO_VISP_INCLUDE_DIR visp3/vs/vpServo.h)
  # vpMeterPixelConversion.h includes OpenCV's calib3d (libopencv-calib3d-dev, a dependency).
  find_path(VSERVO_VISP_OPENCV_INCLUDE_DIR opencv2/calib3d/calib3d.hpp PATH_SUFFIXES opencv4)
  set(_visp_libs vs visual_features robot core)  # the unversioned .so links come with the -dev packages
  set(_visp_vars VSERVO_VISP_INCLUDE_DIR VSERVO_VISP_OPENCV_INCLUDE_DIR)
  foreach(lib ${_visp_libs})
    find_library(VSERVO_VISP_${lib} visp_${lib})
    list(APPEND _visp_vars VSERVO_VISP_${lib})
  endforeach()
  foreach(var ${_visp_vars})
    if(NOT ${var})
      set(VSERVO_VISP_FOUND FALSE)
      return()
    endif()
  endforeach()
  add_library(vservo_visp INTERFACE IMPORTED)
  # Imported include directories are system includes: ViSP's warnings stay out of our builds.
  set_target_properties(vservo_visp PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${VSERVO_VISP_INCLUDE_DIR};${VSERVO_VISP_OPENCV_INCLUDE_DIR}")
  foreach(lib ${_visp_libs})
    set_property(TARGET vservo_visp APPEND PROPERTY INTERFACE_LINK_LIBRARIES ${VSERVO_VISP_${lib}})
  endforeach()
endif()
