vistask_add_test(test_interfaces
  SOURCES test_one_euro_filter.cpp test_pointing_ray.cpp test_gestures.cpp
  LIBS vistask::interfaces)

# display/ (chapter 5)
vistask_add_test(test_display_click_point
  SOURCES display/test_click_point.cpp display/test_compliant_tasks.cpp
  LIBS vistask::interfaces)

# display/ tools: grasp cursor, calibration by clicks, presets, click distances.
vistask_add_test(test_display_tools
  SOURCES display/test_grasp_cursor.cpp display/test_click_distance.cpp
    display/test_click_calibration.cpp display/test_presets.cpp
  LIBS vistask::interfaces vistask::robots visp_io)

# display/ core (issue 14): events, modes, the view model, the scripted front end, on the
# simulated tabletop.
vistask_add_test(test_display_core
  SOURCES display/test_display_click_snap.cpp display/test_display_modes.cpp
          display/test_display_trigger.cpp display/test_display_event_script.cpp
  LIBS vistask::interfaces vistask::robots)

# display/ front ends: the view model drawn on an image, and the vpDisplayX window.
# Under Xvfb, which the test starts itself (skipped only without the Xvfb or xdotool binary).
vistask_add_test(test_display_window
  SOURCES display/test_display_window.cpp
  LIBS vistask::interfaces vistask::robots vistask::report visp_io)
vistask_add_test(test_display_view_image
  SOURCES display/test_view_image.cpp
  LIBS vistask::interfaces vistask::report)

# fixtures/ (chapter 6): the clicked path, the study's measures.
vistask_add_test(test_fixtures
  SOURCES fixtures/test_clicked_path.cpp fixtures/test_metrics.cpp
  LIBS vistask::interfaces)

# display/ coarse-then-fine reaching: the fine stage, its states in the core, the take-over,
# in example 12's world.
vistask_add_test(test_display_fine
  SOURCES display/test_display_fine.cpp
  LIBS vistask::interfaces vistask::robots)

# display/ Compliant mode (issue 14) on the dynamic WAM, in example 11's world.
if(TARGET vistask_example_support)
  vistask_add_test(test_display_compliant
    SOURCES display/test_display_compliant.cpp
    LIBS vistask_example_support vistask::dynamics)
endif()

# fixtures/ operators and masters: the gamepad, the simulated operator, and the bilateral
# master coupled to a slave, both dynamic WAMs.
vistask_add_test(test_fixture_operators
  SOURCES fixtures/test_operators.cpp
  LIBS vistask::interfaces vistask::dynamics)

# fixtures/ the Cartesian fixture (thesis §6.2.3): the law as values, then on the dynamic
# WAM with a pen on a plane, in torque mode and in the core's admittance mode.
if(TARGET vistask::dynamics)
  vistask_add_test(test_cartesian_fixture
    SOURCES fixtures/test_cartesian_fixture.cpp
    LIBS vistask::interfaces vistask::robots vistask::dynamics)
endif()

# fixtures/ the image-space fixture on the dynamic WAM with a pen, a table and a stereo rig.
vistask_add_test(test_image_fixture
  SOURCES fixtures/test_image_fixture.cpp
  LIBS vistask::interfaces vistask::robots vistask::dynamics)

# fixtures/ path switching in the Cartesian fixture (thesis §7.2.3, cake cutting).
vistask_add_test(test_path_switching
  SOURCES fixtures/test_path_switching.cpp
  LIBS vistask::interfaces)

# fixtures/ the study's population of operators (draw_operator): deterministic, within the
# stated ranges, distinct people.
vistask_add_test(test_operator_population
  SOURCES fixtures/test_operator_population.cpp
  LIBS vistask::interfaces)
