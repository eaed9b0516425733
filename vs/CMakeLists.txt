vistask_add_module(vs
  SOURCES
    src/adaptive_gain.cpp
    src/broyden.cpp
    src/uvs_law.cpp
    src/plant.cpp
    src/exploration.cpp
    src/servo_status.cpp
    src/trace.cpp
    src/servo_loop.cpp
    src/interaction.cpp
  PUBLIC vistask::core vistask::tasks visp_core visp_robot
  PRIVATE visp_visual_features Eigen3::Eigen)
