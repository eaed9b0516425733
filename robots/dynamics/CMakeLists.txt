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
  PUBLIC vistask::robots
  PRIVATE dart)
