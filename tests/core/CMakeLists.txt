vistask_add_test(test_core
  SOURCES test_error.cpp test_random.cpp
  LIBS vistask::core)
