vistask_add_test(test_robots
  SOURCES
    test_dh_kinematics.cpp
    test_viper850_kinematics.cpp
    test_arm_models.cpp
    test_kinematics.cpp
    test_simulated_arm.cpp
    test_camera.cpp
    test_pixel_noise.cpp
    test_camera_rig.cpp
    test_image_renderer.cpp
  # perception's corner refinement measures the rendered tags' edges.
  LIBS vistask::robots vistask::perception visp_detection)

# Its own binary: test_rgbd_sensor.cpp replaces the global operator new to count the
# allocations of a frame.
vistask_add_test(test_rgbd
  SOURCES
    test_rgbd_sensor.cpp
    test_tabletop_scene.cpp
    test_pointing_scene.cpp
  LIBS vistask::robots)

# The simulated person, its skeleton tracker and its answers (robots/people).
vistask_add_test(test_people
  SOURCES
    test_person.cpp
    test_skeleton_tracker.cpp
    test_decision_model.cpp
  LIBS vistask::robots)

# The dynamics wing (DART).
vistask_add_test(test_dynamics
  SOURCES test_dynamic_arm.cpp test_dynamic_contact.cpp test_dynamic_objects.cpp
  LIBS vistask::dynamics)

# The dynamic arm of each arm name (robots/dynamics/arm_models.hpp).
vistask_add_test(test_dynamics_arm_models
  SOURCES test_dynamics_arm_models.cpp
  LIBS vistask::dynamics)

# Arm models from URDF files; DART's own URDF loader (dart-utils-urdf) reads the same files
# as the reference.
find_package(DART 6.12 REQUIRED COMPONENTS utils-urdf CONFIG)
vistask_add_test(test_urdf_model
  SOURCES test_urdf_model.cpp
  LIBS vistask::dynamics dart dart-utils-urdf)
target_compile_definitions(test_urdf_model PRIVATE
  VISTASK_URDF_MODELS_DIR="${PROJECT_SOURCE_DIR}/robots/dynamics/models"
  VISTASK_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# What the renderers see of a dynamic world (robots/dynamics/scene_view.hpp); the tag
# detector finds the drawer's tag.
target_sources(test_dynamics PRIVATE test_scene_view.cpp)
target_link_libraries(test_dynamics PRIVATE vistask::perception)
