# The model answer as a normal program (interactive, with freeglut), warnings on.
#   cmake -S reference -B build/reference && cmake --build build/reference
cmake_minimum_required(VERSION 3.16)
project(kfgrade_reference CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(OpenGL REQUIRED)
find_package(GLUT REQUIRED)
set(TEMPLATE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../student_template)
add_executable(keyframe_reference keyframe_sample.cpp ${TEMPLATE_DIR}/keyframe_framework.cpp)
target_include_directories(keyframe_reference PRIVATE ${TEMPLATE_DIR})
target_compile_options(keyframe_reference PRIVATE -Wall -Wextra)
target_link_libraries(keyframe_reference PRIVATE GLUT::GLUT OpenGL::GL OpenGL::GLU)
