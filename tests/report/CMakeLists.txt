vistask_add_test(test_report
  SOURCES test_columns.cpp test_trace_csv.cpp test_error_plot.cpp test_report.cpp test_progress.cpp
  LIBS vistask::report visp_robot)

# The examples' reports (examples/): each opens as one page with every file it names, and its
# camera images carry legends (check_report); a folder that cannot be made is refused with
# exit status 1 before the run.
if(VISTASK_BUILD_EXAMPLES)
  add_executable(check_report check_report.cpp)
  target_link_libraries(check_report PRIVATE vistask::report visp_io vistask_warnings)

  function(vistask_example_report name)
    cmake_parse_arguments(R "" "" "ARGS" ${ARGN})
    add_test(NAME example_report_${name}
             COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${name}> "-DARGS=${R_ARGS}"
                     -DDIR=${CMAKE_CURRENT_BINARY_DIR}/report_${name}
                     -DCHECK=$<TARGET_FILE:check_report>
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/example_report.cmake)
  endfunction()
  vistask_example_report(01_hexagon_grasp)
  vistask_example_report(02_ibvs_four_points)
  vistask_example_report(03_eye_in_hand_tag_servo ARGS --law uvs)
  vistask_example_report(04_hand_eye_calibration ARGS --poses 6)
  vistask_example_report(05_uvs_eye_in_hand_dots)
  vistask_example_report(06_tabletop_objects ARGS --seed 2)
  vistask_example_report(07_grasp_dialogue)
  vistask_example_report(08_pointing_pick_and_place ARGS --seed 2 --objects 1)
  vistask_example_report(09_pizza ARGS --seed 1 --ingredients 1)

  set(programs "")
  foreach(example 01_hexagon_grasp 02_ibvs_four_points 03_eye_in_hand_tag_servo
                  04_hand_eye_calibration 05_uvs_eye_in_hand_dots 06_tabletop_objects
                  07_grasp_dialogue 08_pointing_pick_and_place 09_pizza)
    list(APPEND programs $<TARGET_FILE:${example}>)
  endforeach()
  add_test(NAME example_report_refused
           COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${programs}"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_refused
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/example_report_refused.cmake)
endif()

# The installed module from a separate project: find_package(vistask COMPONENTS report)
# searches for none of the packages of robots and perception (nor DART).
add_test(NAME consumer_find_package_report
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
          "-DFLAGS=${VISTASK_SANITIZE_FLAGS}" "-DFORBIDDEN_PACKAGES=PCL;octomap;DART"
          -P ${PROJECT_SOURCE_DIR}/tests/consumer/run.cmake)
set_tests_properties(consumer_find_package_report PROPERTIES TIMEOUT 600)
