# Synthetic camera images of the arm and the measurement of the marks from their pixels.
# OpenCV core and imgproc only: reading and writing image or video files is the CLI's business.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(vservo_vision render.cpp)
add_library(vservo::vision ALIAS vservo_vision)
target_include_directories(vservo_vision PUBLIC ${PROJECT_SOURCE_DIR})
# OpenCV_LIBS holds the imported targets opencv_core and opencv_imgproc; their headers come in
# as system includes, which keeps OpenCV's C++20 enum-arithmetic warnings out of our builds.
target_link_libraries(vservo_vision PUBLIC vservo::sim ${OpenCV_LIBS})
if(TARGET vservo_warnings)
  target_link_libraries(vservo_vision PRIVATE vservo_warnings)
endif()
