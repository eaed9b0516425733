find_package(CLI11 REQUIRED)

add_library(vistask_example_support STATIC common/pointing_world.cpp
            common/pointing_report.cpp)
target_include_directories(vistask_example_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# visp_vs: examples 02 and 03 run ViSP's vpServo beside vistask's laws.
target_link_libraries(vistask_example_support PUBLIC vistask::vs vistask::report vistask::robots
                      vistask::perception vistask::interfaces visp_vs visp_vision visp_io
                      PRIVATE vistask_warnings)

function(vistask_add_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vistask_example_support CLI11::CLI11 vistask_warnings)
endfunction()

vistask_add_example(01_hexagon_grasp)
# --dynamics (examples/common/dynamic_drive.hpp): the arm through its DART model.
target_link_libraries(01_hexagon_grasp PRIVATE vistask::config vistask::dynamics)
vistask_add_example(02_ibvs_four_points)
vistask_add_example(03_eye_in_hand_tag_servo)
target_link_libraries(03_eye_in_hand_tag_servo PRIVATE vistask::perception vistask::config
                      visp_visual_features vistask::dynamics)
vistask_add_example(04_hand_eye_calibration)
target_link_libraries(04_hand_eye_calibration PRIVATE vistask::perception vistask::config
                      visp_vision)
add_subdirectory(tools)
vistask_add_example(05_uvs_eye_in_hand_dots)
target_link_libraries(05_uvs_eye_in_hand_dots PRIVATE vistask::perception vistask::dynamics)
vistask_add_example(06_tabletop_objects)
# Tasks, the loop and the simulation only (no perception).
add_executable(07_grasp_dialogue 07_grasp_dialogue.cpp)
target_link_libraries(07_grasp_dialogue PRIVATE vistask::vs vistask::report vistask::robots
                      vistask::dynamics CLI11::CLI11 vistask_warnings)
target_include_directories(07_grasp_dialogue PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
vistask_add_example(08_pointing_pick_and_place)
# --dynamics (examples/common/dynamic_pointing.hpp): the arm, its gripper and the objects in DART.
target_link_libraries(08_pointing_pick_and_place PRIVATE vistask::dynamics)
add_executable(pointing_study studies/pointing_study.cpp)
target_link_libraries(pointing_study PRIVATE vistask_example_support CLI11::CLI11 vistask_warnings)
# Issue 14, study 2 (inputs needed per task): the simulated Jaco-style joystick user
# (common/joystick_user.hpp) and the study of the display interface against it.
target_sources(vistask_example_support PRIVATE common/joystick_user.cpp)
add_executable(display_inputs_study studies/display_inputs_study.cpp)
target_link_libraries(display_inputs_study PRIVATE vistask_example_support CLI11::CLI11
                      vistask_warnings)
vistask_add_example(09_pizza)
# 10: a scripted session of the display-based selection interface (thesis ch. 5).
vistask_add_example(10_display_pick)
# 12: coarse-then-fine reaching (thesis §5.4.2): the straw, the scene view then the hand view.
vistask_add_example(12_coarse_to_fine)
# Study 1 of the display interface: reaching precision, coarse only and coarse + fine.
add_executable(display_reaching_study studies/display_reaching_study.cpp)
target_link_libraries(display_reaching_study PRIVATE vistask_example_support CLI11::CLI11
                      vistask_warnings)


# 11: the display interface's Compliant mode on the dynamic WAM (thesis §5.2.1.5, §5.2.2.4).
vistask_add_example(11_display_compliant)
target_link_libraries(11_display_compliant PRIVATE vistask::dynamics)
# Study 3: the Compliant tasks repeated with seeded variations (thesis §5.3).
add_executable(display_compliant_study studies/display_compliant_study.cpp)
target_link_libraries(display_compliant_study PRIVATE vistask_example_support vistask::dynamics
                      CLI11::CLI11 vistask_warnings)

# 13: drawing a clicked path on the dynamic WAM in the four configurations of the
# path-fixture study (thesis ch. 6); the wiring is common/path_drawing.hpp.
vistask_add_example(13_path_fixture)
target_link_libraries(13_path_fixture PRIVATE vistask::dynamics)

# 14: writing on a ball, a clicked 3D path drawn with the pen on the dynamic WAM (thesis
# ch. 6); the wiring is common/path_drawing.hpp with common/ball_drawing.hpp's scene.
vistask_add_example(14_writing_on_a_ball)
target_link_libraries(14_writing_on_a_ball PRIVATE vistask::dynamics)

# 15: cake cutting, path switching in the Cartesian fixture on the dynamic WAM (thesis §7.2.3).
vistask_add_example(15_cake_cutting)
target_link_libraries(15_cake_cutting PRIVATE vistask::dynamics)

# The path-fixture teleoperation study (thesis §6.3, Tables 6.2, 6.3): simulated operators
# drawn per person, the four configurations, the image-space fixture and a calibration error.
add_executable(fixture_study studies/fixture_study.cpp)
target_link_libraries(fixture_study PRIVATE vistask_example_support vistask::dynamics
                      CLI11::CLI11 vistask_warnings)
