vistask_add_test(test_integration
  SOURCES test_hexagon_grasp.cpp test_exploration_vs_finite_differences.cpp test_moving_target.cpp test_priorities.cpp test_rebuilt_task.cpp test_pointing_actions.cpp test_pointing_dialogue.cpp test_pointing_selection.cpp
  LIBS vistask_test_support vistask::interfaces)

# The rendered hand-eye set-up is the one the example runs (built with the examples).
if(TARGET vistask_example_support)
  vistask_add_test(test_hand_eye_rendered
    SOURCES test_hand_eye_rendered.cpp
    LIBS vistask_example_support)
endif()

# Issue bar of the tag servo: every law converges on rendered images (2 grey levels of
# noise) with the true corners within 0.5 px and the camera within 1 mm and 0.1 deg of
# the desired pose; the example's --check makes the run fail otherwise.
if(TARGET 03_eye_in_hand_tag_servo)
  add_test(NAME example_03_tag_servo_accuracy
           COMMAND 03_eye_in_hand_tag_servo --law all --check 0.5 1.0 0.1
                   --report ${CMAKE_CURRENT_BINARY_DIR}/report_03)
  set_tests_properties(example_03_tag_servo_accuracy PROPERTIES PASS_REGULAR_EXPRESSION "check: passed")
endif()

# Example 06 on one seeded scene: every object found, nothing spurious, by both paths.
if(TARGET 06_tabletop_objects)
  add_test(NAME example_06_tabletop_objects
           COMMAND 06_tabletop_objects --seed 2 --reference --report ${CMAKE_CURRENT_BINARY_DIR}/report_06)
  set_tests_properties(example_06_tabletop_objects PROPERTIES
    PASS_REGULAR_EXPRESSION "fast path: Ok.*8 of 8 objects [^\n]* 0 spurious.*PCL reference: Ok.*8 of 8 objects [^\n]* 0 spurious")
endif()

# Example 07: the dialogue says no, then yes, and grasps.
if(TARGET 07_grasp_dialogue)
  add_test(NAME example_07_grasp_dialogue COMMAND 07_grasp_dialogue --answers no,yes
           --report ${CMAKE_CURRENT_BINARY_DIR}/report_07)
  set_tests_properties(example_07_grasp_dialogue PROPERTIES
    PASS_REGULAR_EXPRESSION "confirm  --no--> approach.*confirm  --yes--> grasp.*07_grasp_dialogue: done")
endif()

# Example 08: the whole pointing dialogue with the simulated person, on each arm; both
# objects land in the containers the person pointed at (ground truth).
if(TARGET 08_pointing_pick_and_place)
  foreach(arm wam jaco viper850)
    add_test(NAME example_08_pointing_${arm} COMMAND 08_pointing_pick_and_place --arm ${arm} --seed 2
             --report ${CMAKE_CURRENT_BINARY_DIR}/report_08_${arm})
    set_tests_properties(example_08_pointing_${arm} PROPERTIES
      PASS_REGULAR_EXPRESSION "08_pointing_pick_and_place: 2 of 2 placed")
  endforeach()
endif()

# Example 08's report folder: written (timeline, trace, the images of the selections and the
# questions), and refused with exit code 1 before the run when it cannot be created.
if(TARGET 08_pointing_pick_and_place)
  add_test(NAME example_08_pointing_report
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:08_pointing_pick_and_place>
                   -DDIR=${CMAKE_CURRENT_BINARY_DIR}/report_08
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/example_08_report.cmake)
  add_test(NAME example_08_pointing_report_refused
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:08_pointing_pick_and_place>
                   -DDIR=/dev/null/report_08 -DREFUSED=ON
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/example_08_report.cmake)
endif()

# Example 09: two ingredients onto the tray, then Finish puts the tray in the oven (ground
# truth).
if(TARGET 09_pizza)
  add_test(NAME example_09_pizza COMMAND 09_pizza --seed 1 --report ${CMAKE_CURRENT_BINARY_DIR}/report_09)
  set_tests_properties(example_09_pizza PROPERTIES
    PASS_REGULAR_EXPRESSION "09_pizza: 2 of 2 ingredients on the tray, the tray in the oven, dialogue finished.*report: .*report_09/report.md \\([1-9][0-9]* images\\)")
endif()

# The hexagon grasp on the dynamic arms (robots/dynamics, DART).
vistask_add_test(test_dynamics_integration
  SOURCES test_dynamic_hexagon_grasp.cpp test_dynamic_compliance.cpp
  LIBS vistask_test_support vistask::dynamics vistask::interfaces)

# Example 10: pick and place through the display interface (1D list, General Place, 2D
# click): the right objects grasped, placed within 3 cm of the clicks; the events the user
# gave written, and run again from the file to the same result; a malformed event file
# refused with exit 1 and one line naming the file and line.
if(TARGET 10_display_pick)
  add_test(NAME example_10_display_pick
           COMMAND 10_display_pick --write-events ${CMAKE_CURRENT_BINARY_DIR}/display_session.events
                   --report ${CMAKE_CURRENT_BINARY_DIR}/report_10_display_pick)
  set_tests_properties(example_10_display_pick PROPERTIES
    FIXTURES_SETUP display_session
    PASS_REGULAR_EXPRESSION "1D list +at the top approach.*grasped scene solid [0-9]+, the selected object.*placed scene solid [0-9]+ [0-2][.][0-9] cm.*2D click +at the top approach.*10_display_pick: 4 of 4 commits reached within 1 cm, 2 of 2 picks the selected object, 2 of 2 places within 3 cm.*done")
  add_test(NAME example_10_display_pick_from_file
           COMMAND 10_display_pick --events ${CMAKE_CURRENT_BINARY_DIR}/display_session.events
                   --report ${CMAKE_CURRENT_BINARY_DIR}/report_10_display_pick_replay)
  set_tests_properties(example_10_display_pick_from_file PROPERTIES
    FIXTURES_REQUIRED display_session
    PASS_REGULAR_EXPRESSION "4 of 4 commits reached within 1 cm, 2 of 2 picks the selected object, 2 of 2 places within 3 cm.*done")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/display_bad.events "0 confirm\n0.5 cycle\n1 jump\n")
  add_test(NAME example_10_display_pick_malformed_events
           COMMAND ${CMAKE_COMMAND}
                   "-DCOMMAND=$<TARGET_FILE:10_display_pick>;--events;${CMAKE_CURRENT_BINARY_DIR}/display_bad.events;--report;${CMAKE_CURRENT_BINARY_DIR}/report_10_bad"
                   -DCODE=1 "-DSTDERR=^10_display_pick: [^\n]*/display_bad.events:3: unknown event 'jump'"
                   -P ${PROJECT_SOURCE_DIR}/tests/examples/expect_status.cmake)
endif()
