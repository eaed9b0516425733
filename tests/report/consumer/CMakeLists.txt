# A user of the installed report module alone: find_package(vistask COMPONENTS report) finds
# tasks and vs with it, and none of the packages of robots and perception.
cmake_minimum_required(VERSION 3.16)
project(vistask_report_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vistask 0.1 REQUIRED COMPONENTS report)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vistask::report)
