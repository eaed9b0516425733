vistask_add_module(tasks
  SOURCES
    src/decidability.cpp
    src/image_line.cpp
    src/primitives.cpp
    src/task.cpp
    src/sequence.cpp
  PUBLIC vistask::core visp_core)
