# vistask::config, the files a user edits instead of recompiling: scenes, camera rigs and
# task sequences in YAML (yaml-cpp), read once into validated values, every error naming
# the file, the line and the key; and calibration results in ViSP's formats (vpPoseVector
# YAML).
find_package(yaml-cpp REQUIRED)
vistask_add_module(config
  SOURCES
    src/yaml_reader.cpp
    src/rig_file.cpp
    src/task_file.cpp
    src/scene_file.cpp
    src/pose_file.cpp
  PUBLIC vistask::core vistask::tasks vistask::vs vistask::robots visp_core
  PRIVATE yaml-cpp)
