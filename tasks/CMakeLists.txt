vistask_add_module(tasks
  SOURCES
    src/cartesian.cpp
    src/conic.cpp
    src/decidability.cpp
    src/dof_selection.cpp
    src/image_line.cpp
    src/joint.cpp
    src/polyline.cpp
    src/primitive.cpp
    src/primitives.cpp
    src/target.cpp
    src/task.cpp
    src/testing.cpp
    src/unit.cpp
  PUBLIC vistask::core visp_core)
