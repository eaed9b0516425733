# The command-line tools (examples/tools) run as child processes on bad options and files.

# vistask_detect_tags: each bad option and file (test_detect_tags_cli), and 1,000 seeded
# mutations of each image of tests/data (test_detect_tags_mutations).
if(TARGET vistask_detect_tags)
  vistask_add_test(test_detect_tags_cli
    SOURCES test_detect_tags_cli.cpp
    LIBS)
  target_compile_definitions(test_detect_tags_cli PRIVATE
    VISTASK_DETECT_TAGS_EXE="$<TARGET_FILE:vistask_detect_tags>"
    VISTASK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  add_dependencies(test_detect_tags_cli vistask_detect_tags)

  vistask_add_test(test_detect_tags_mutations
    SOURCES test_detect_tags_mutations.cpp
    LIBS vistask_detect_tags_body)
  target_compile_definitions(test_detect_tags_mutations PRIVATE
    VISTASK_DETECT_TAGS_EXE="$<TARGET_FILE:vistask_detect_tags>"
    VISTASK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  add_dependencies(test_detect_tags_mutations vistask_detect_tags)
endif()

# vistask_tabletop_pcd on 10000 seeded mutations of the PCD files in tests/data/pcd, all
# through the library in-process (0.4 s a thousand); 1000 of them, spread over the 10000,
# through the tool's function in a forked child (the test's libraries already loaded), each
# with a 5 s limit; and 20 of those also through the program (fork and exec: 0.2-1.2 s
# each, mostly the dynamic loader's symbol lookups in its ~100 libraries), which must end
# the same way.
if(TARGET vistask_tabletop_pcd)
  add_executable(pcd_mutations pcd_mutations.cpp)
  target_link_libraries(pcd_mutations PRIVATE vistask_tabletop_pcd_body vistask_warnings)
  add_test(NAME tool_tabletop_pcd_mutations
           COMMAND pcd_mutations $<TARGET_FILE:vistask_tabletop_pcd>
                   ${PROJECT_SOURCE_DIR}/tests/data/pcd 10000 1000 20)
  set_tests_properties(tool_tabletop_pcd_mutations PROPERTIES TIMEOUT 300)

  # The issue's reproducers (tests/data/pcd/hostile), each with the status and the message
  # that names the problem: 1 for a bad file, 2 for a bad command line or option value.
  set(hostile ${PROJECT_SOURCE_DIR}/tests/data/pcd/hostile)
  set(tool $<TARGET_FILE:vistask_tabletop_pcd>)
  function(tool_case name code regex)
    add_test(NAME tool_tabletop_pcd_${name}
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${tool};${ARGN}" -DCODE=${code}
                     "-DSTDERR=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  endfunction()
  tool_case(count_minus_1 1 "COUNT of field 'y' is '-1'" ${hostile}/count_minus_1.pcd)
  tool_case(size_minus_1 1 "SIZE of field 'y' is '-1'" ${hostile}/size_minus_1.pcd)
  tool_case(count_2_31_minus_1 1 "COUNT of field 'z' is '2147483647'"
            ${hostile}/count_2_31_minus_1.pcd)
  tool_case(count_2_31 1 "COUNT of field 'z' is '2147483648'" ${hostile}/count_2_31.pcd)
  foreach(data ascii binary binary_compressed)
    tool_case(points_2e8_${data} 1 "POINTS 200000000 of 16 bytes is more than the 2147483648-byte"
              ${hostile}/points_2e8_${data}.pcd)
  endforeach()
  tool_case(x_unsigned 1 "field 'x' \\(U 4, COUNT 1\\): x, y and z must be F 4 or F 8"
            ${hostile}/x_unsigned.pcd)
  tool_case(x_count_2 1 "field 'x' \\(F 4, COUNT 2\\)" ${hostile}/x_count_2.pcd)
  tool_case(duplicate_x 1 "field 'x' appears twice" ${hostile}/duplicate_x.pcd)
  tool_case(ascii_not_a_number 1 "line 12: 'abc' is not a value of field 'y'"
            ${hostile}/ascii_not_a_number.pcd)
  tool_case(ascii_short_line 1 "line 12: point 2 has 2 numbers, the fields need 3"
            ${hostile}/ascii_short_line.pcd)
  tool_case(data_foo 1 "DATA 'foo' is not ascii, binary or binary_compressed"
            ${hostile}/data_foo.pcd)
  tool_case(cut_before_width 1 "before its WIDTH line" ${hostile}/cut_before_width.pcd)
  tool_case(directory 1 "is a directory, not a regular file" ${hostile})
  tool_case(dev_zero 1 "'/dev/zero': is a character device, not a regular file" /dev/zero)
  tool_case(no_file 2 "FILE is required")
  tool_case(unknown_option 2 "--colour" ${hostile}/far_x.pcd --colour)
  tool_case(bad_number 2 "--voxel" ${hostile}/far_x.pcd --voxel abc)
  tool_case(bad_value 2 "voxel_size must be > 0 \\(got -1\\)" ${hostile}/far_x.pcd --voxel -1)
  # Read, segmented, and said: a finite x of 2.9e38 through the reference (PCL's kd-tree
  # aborted on it), a cloud 18 km wide at the default 1 cm leaf.
  add_test(NAME tool_tabletop_pcd_far_x
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${tool};${hostile}/far_x.pcd;--reference" -DCODE=0
                   "-DSTDOUT=1 point left out \\(beyond 10000 m or not finite\\)\nstatus NoPlane"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  add_test(NAME tool_tabletop_pcd_voxel_overflow
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${tool};${hostile}/wide_extent.pcd" -DCODE=0
                   "-DSTDOUT=voxel [0-9.]+ m: 0.01 m would overflow PCL's voxel indices"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  # The valid seeds: the table and its two boxes.
  foreach(data ascii binary compressed)
    add_test(NAME tool_tabletop_pcd_seed_${data}
             COMMAND ${CMAKE_COMMAND}
                     "-DCOMMAND=${tool};${PROJECT_SOURCE_DIR}/tests/data/pcd/tabletop_64x48_${data}.pcd;--up;0,0,-1;--min-points;20"
                     -DCODE=0 "-DSTDOUT=status Ok\n[^\n]*\n2 objects\nobject 1: 130 points"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  endforeach()
endif()
