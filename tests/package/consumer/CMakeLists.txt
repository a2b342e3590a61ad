# A program outside fieldray's tree, built against an installed fieldray only (README "C++";
# tests/package/package_check.cmake builds and runs it).
cmake_minimum_required(VERSION 3.20)
project(fieldray_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(fieldray 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fieldray::fieldray)
