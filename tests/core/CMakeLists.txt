vistask_add_test(test_core
  SOURCES test_error.cpp test_random.cpp test_rotation.cpp test_look_at.cpp
          test_tag_family.cpp test_skeleton.cpp test_csv.cpp
  LIBS vistask::core)
