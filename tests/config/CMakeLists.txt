vistask_add_test(test_config
  SOURCES test_scene_file.cpp test_rig_file.cpp test_task_file.cpp test_pose_file.cpp
  LIBS vistask::config)
target_compile_definitions(test_config PRIVATE
  VISTASK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  VISTASK_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes")
