# Synthetic camera images of the arm and the measurement of the marks from their pixels.
# OpenCV core and imgproc only: reading and writing image or video files is the CLI's business.
#
# Debian ships OpenCVConfig.cmake only in libopencv-dev, which pulls in every OpenCV module
# (VTK, Qt, GStreamer: about a gigabyte); libopencv-core-dev and libopencv-imgproc-dev carry
# the headers and libraries alone, which are found here directly.
find_path(VSERVO_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(VSERVO_OPENCV_CORE opencv_core REQUIRED)
find_library(VSERVO_OPENCV_IMGPROC opencv_imgproc REQUIRED)
foreach(lib CORE IMGPROC)
  string(TOLOWER ${lib} name)
  add_library(vservo_opencv_${name} UNKNOWN IMPORTED)
  # Imported include directories are system includes: OpenCV's C++20 enum-arithmetic
  # warnings stay out of our builds.
  set_target_properties(vservo_opencv_${name} PROPERTIES
    IMPORTED_LOCATION ${VSERVO_OPENCV_${lib}}
    INTERFACE_INCLUDE_DIRECTORIES ${VSERVO_OPENCV_INCLUDE_DIR})
endforeach()

add_library(vservo_vision render.cpp)
add_library(vservo::vision ALIAS vservo_vision)
target_include_directories(vservo_vision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vservo_vision PUBLIC vservo::sim vservo_opencv_core vservo_opencv_imgproc)
if(TARGET vservo_warnings)
  target_link_libraries(vservo_vision PRIVATE vservo_warnings)
endif()
