# vistask::dynamics, the robots' dynamics wing: arms with link inertias under torque
# control, integrated by DART (its FCL collision detector). Its own target so that the
# kinematic simulation (vistask::robots), vs and tasks stay free of DART.
vistask_add_module(dynamics
  SOURCES
    src/arm_dynamics_model.cpp
    src/arm_models.cpp
    src/dynamic_arm.cpp
    src/joint_control.cpp
    src/dynamic_joint_drive.cpp
    src/dynamic_world.cpp
    src/tool_model.cpp
    src/wrist_sensor.cpp
    src/pen_trace.cpp
    src/urdf_model.cpp
  PUBLIC vistask::robots
  PRIVATE dart tinyxml2::tinyxml2)

# The URDF files of the built-in arms (to_urdf of the code-built models; the test
# UrdfModel.CommittedFilesAreTheGeneratedOnes keeps them equal), found by
# urdf_model_directory().
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vistask/models
  FILES_MATCHING PATTERN "*.urdf")
target_compile_definitions(vistask_dynamics PRIVATE
  VISTASK_URDF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
  VISTASK_URDF_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vistask/models")

# What the renderers see of a DynamicWorld (scene_view.hpp): solids, tags and dots bound to
# its bodies.
target_sources(vistask_dynamics PRIVATE src/scene_view.cpp)
