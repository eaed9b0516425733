vistask_add_module(vs
  SOURCES
    src/adaptive_gain.cpp
    src/admittance.cpp
    src/broyden.cpp
    src/command.cpp
    src/exploration.cpp
    src/feature_broyden.cpp
    src/interaction.cpp
    src/jacobian_estimator.cpp
    src/plant.cpp
    src/priority_law.cpp
    src/servo_loop.cpp
    src/servo_status.cpp
    src/stop_cause.cpp
    src/stage.cpp
    src/state_machine.cpp
    src/trace.cpp
    src/uvs_law.cpp
    src/windowed_estimator.cpp
  PUBLIC vistask::core vistask::tasks visp_core visp_robot
  PRIVATE visp_visual_features Eigen3::Eigen)
