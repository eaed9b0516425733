vistask_add_test(test_tasks
  SOURCES test_conic.cpp test_image_line.cpp test_joint.cpp test_polyline.cpp test_primitives.cpp test_task.cpp test_target.cpp test_testing.cpp
  LIBS vistask::tasks)
