vistask_add_test(test_core
  SOURCES test_error.cpp
  LIBS vistask::core)
