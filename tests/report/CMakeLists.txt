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
  vistask_example_report(05_uvs_eye_in_hand_dots)

  set(programs "")
  foreach(example 01_hexagon_grasp 05_uvs_eye_in_hand_dots)
    list(APPEND programs $<TARGET_FILE:${example}>)
  endforeach()
  add_test(NAME example_report_refused
           COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${programs}"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_refused
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/example_report_refused.cmake)
endif()
