# A tasks-only user of an installed vistask: find_package(vistask COMPONENTS tasks vs) must
# load tasks, vs and core without searching for PCL, OctoMap or DART (run.cmake checks the
# configure log and the cache for it).
cmake_minimum_required(VERSION 3.16)
project(vistask_consumer_tasks_vs CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vistask 0.1 REQUIRED COMPONENTS tasks vs)
foreach(other robots perception)
  if(TARGET vistask::${other})
    message(FATAL_ERROR "find_package(vistask COMPONENTS tasks vs) loaded vistask::${other}")
  endif()
endforeach()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vistask::tasks vistask::vs)
