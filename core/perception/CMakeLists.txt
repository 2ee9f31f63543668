# Perception: camera models, headless RGB-D rendering, fusion into heightmap + colormap.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# The narrow Debian packages libopencv-{core,imgproc,imgcodecs}-dev ship no OpenCVConfig.cmake
# (that lives in libopencv-dev), so fall back to finding the three libraries directly.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  set(INK_OPENCV_LIBS opencv_core opencv_imgproc opencv_imgcodecs)
else()
  find_path(INK_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  set(INK_OPENCV_LIBS)
  foreach(m core imgproc imgcodecs)
    find_library(INK_OPENCV_${m} opencv_${m} REQUIRED)
    list(APPEND INK_OPENCV_LIBS ${INK_OPENCV_${m}})
  endforeach()
endif()
add_library(ink_perception
  camera.cpp
  triangle_mesh.cpp
  scene_mesh.cpp
  rasterizer.cpp
  depth_noise.cpp
  heightmap_fusion.cpp
  heightmap_io.cpp
  rgbd_capture.cpp
)
add_library(ink::perception ALIAS ink_perception)
target_include_directories(ink_perception PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_perception
  PUBLIC ink_terrain ink_scene ink_util Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json ${INK_OPENCV_LIBS})
if(NOT OpenCV_FOUND)
  target_include_directories(ink_perception PRIVATE ${INK_OPENCV_INCLUDE})
endif()
