find_package(GTest REQUIRED)
include(GoogleTest)

# vistask_add_test(<name> SOURCES ... LIBS ...): one GoogleTest executable, its tests
# registered with ctest.
function(vistask_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main vistask_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(tasks)
add_subdirectory(vs)
add_subdirectory(report)
add_subdirectory(robots)
add_subdirectory(perception)
add_subdirectory(interfaces)
add_subdirectory(config)
add_subdirectory(support)
add_subdirectory(integration)
add_subdirectory(tools)
add_subdirectory(tutorials)
add_subdirectory(examples)

# The installed package, used from a separate project through find_package(vistask).
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
          "-DFLAGS=${VISTASK_SANITIZE_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 600)
# A tasks-only user: find_package(vistask COMPONENTS tasks vs) searches for none of the
# packages of robots and perception (nor DART).
add_test(NAME consumer_find_package_tasks_vs
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer/tasks_vs
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_tasks_vs
          "-DFLAGS=${VISTASK_SANITIZE_FLAGS}" "-DFORBIDDEN_PACKAGES=PCL;octomap;DART"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_find_package_tasks_vs PROPERTIES TIMEOUT 600)
# A user who copies the README's task and keeps every default of vs::ServoParams: it must
# converge at 0.3 px of pixel noise on the WAM, the Jaco and the Viper850.
add_test(NAME consumer_default_servo
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer/default_servo
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_default_servo
          "-DFLAGS=${VISTASK_SANITIZE_FLAGS}" "-DFORBIDDEN_PACKAGES=PCL;octomap;DART"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_default_servo PROPERTIES TIMEOUT 600)
if(VISTASK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
