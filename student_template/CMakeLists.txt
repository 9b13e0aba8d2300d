# For Visual Studio (File > Open > CMake...) or any CMake build.
# Visual Studio では「ファイル > 開く > CMake」でこのフォルダーを開きます。
# Needs freeglut and GLM (e.g. vcpkg install freeglut glm).
cmake_minimum_required(VERSION 3.16)
project(keyframe_sample CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(OpenGL REQUIRED)
find_package(GLUT REQUIRED)
find_package(glm CONFIG QUIET)
add_executable(keyframe_sample keyframe_sample.cpp keyframe_framework.cpp)
target_link_libraries(keyframe_sample PRIVATE GLUT::GLUT OpenGL::GL OpenGL::GLU)
if(glm_FOUND)
  target_link_libraries(keyframe_sample PRIVATE glm::glm)
endif()
