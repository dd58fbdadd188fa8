# A tiny project that uses the installed avatar package, as a researcher's code would.
cmake_minimum_required(VERSION 3.18)
project(avatar_downstream LANGUAGES CXX)
find_package(avatar REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE avatar::avatar)
