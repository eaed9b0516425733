vistask_add_module(robots
  SOURCES
    src/dh_kinematics.cpp
    src/viper850_kinematics.cpp
    src/arm_models.cpp
    src/simulated_arm.cpp
    src/camera.cpp
    src/marker.cpp
    src/pixel_noise.cpp
    src/camera_rig.cpp
    src/hexagon_scene.cpp
    src/render_scene.cpp
    src/image_renderer.cpp
    src/rgbd_scene.cpp
    src/rgbd_frame.cpp
    src/rgbd_sensor.cpp
    src/tabletop_scene.cpp
  PUBLIC vistask::core vistask::tasks visp_core visp_robot
  PRIVATE PkgConfig::APRILTAG)

# The RGB-D sensor's per-pixel passes use no floating-point exceptions; without trapping math
# the compiler may vectorise their branch-free selects.
set_source_files_properties(src/rgbd_sensor.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>")
