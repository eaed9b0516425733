# A user who copies the README's task and keeps every default of vs::ServoParams: the
# hexagon grasp under pixel noise on the three simulated arms, against an installed vistask.
cmake_minimum_required(VERSION 3.16)
project(vistask_consumer_default_servo CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(vistask 0.1 REQUIRED COMPONENTS tasks vs robots)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vistask::tasks vistask::vs vistask::robots)
