# vistask::robots, the simulated world, by wing: arms/ (kinematic models, the inverse
# kinematics, the simulated vpRobot), cameras/ (cameras and rigs, markers, pixel noise,
# rendered images), rgbd/ (the RGB-D sensor and its scenes of primitives), scenes/ (the
# hexagon grasp and the random tabletops), people/ (the simulated person of the pointing
# interface, its skeleton tracker and its answers).
vistask_add_module(robots
  SOURCES
    src/arms/dh_kinematics.cpp
    src/arms/viper850_kinematics.cpp
    src/arms/arm_models.cpp
    src/arms/kinematics.cpp
    src/arms/simulated_arm.cpp
    src/cameras/camera.cpp
    src/cameras/marker.cpp
    src/cameras/pixel_noise.cpp
    src/cameras/camera_rig.cpp
    src/cameras/render_scene.cpp
    src/cameras/image_renderer.cpp
    src/rgbd/rgbd_scene.cpp
    src/rgbd/rgbd_frame.cpp
    src/rgbd/rgbd_sensor.cpp
    src/scenes/hexagon_scene.cpp
    src/scenes/tabletop_scene.cpp
    src/scenes/pointing_scene.cpp
    src/people/body_dimensions.cpp
    src/people/aiming.cpp
    src/people/person.cpp
    src/people/skeleton_tracker.cpp
    src/people/decision_model.cpp
  PUBLIC vistask::core vistask::tasks visp_core visp_robot
  PRIVATE PkgConfig::APRILTAG)

# The RGB-D sensor's per-pixel passes use no floating-point exceptions; without trapping math
# the compiler may vectorise their branch-free selects.
set_source_files_properties(src/rgbd/rgbd_sensor.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>")

# The dynamics wing (DART): its own module, vistask::dynamics.
add_subdirectory(dynamics)
