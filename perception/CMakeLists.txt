# vistask::perception: tags, dots and hand-eye calibration on ViSP; clouds, tabletop
# objects, normals and octree rays on PCL and OctoMap. It stands beside the task module, not
# on it: its results are its own types (the dot tracker's named points are copied into views
# above both modules, e.g. examples/common/dot_views.hpp). PCL and OctoMap stay private: their headers
# are included from this module's .cpp files only.
vistask_add_module(perception
  SOURCES
    src/tag_pose_choice.cpp
    src/quad_refinement.cpp
    src/tag_detector.cpp
    src/image_io.cpp
    src/hand_eye.cpp
    src/registration.cpp
    src/calibration_poses.cpp
    src/dot_tracker.cpp
    src/cloud.cpp
    src/pcl_cloud.cpp
    src/pcd_io.cpp
    src/tabletop_common.cpp
    src/tabletop_pcl.cpp
    src/tabletop_fast.cpp
    src/tabletop_textbook.cpp
    src/normals.cpp
    src/octree_map.cpp
    src/snapping.cpp
  PUBLIC vistask::core visp_core visp_detection visp_blob
  PRIVATE visp_io visp_vision opencv_core opencv_imgproc opencv_calib3d PNG::PNG JPEG::JPEG ${PCL_LIBRARIES} ${OCTOMAP_LIBRARIES})
target_include_directories(vistask_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(vistask_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(vistask_perception PRIVATE Eigen3::Eigen)
# The tabletop fast path's per-pixel passes are written branch-free for the vectoriser,
# which does not turn comparisons into masks while they may raise floating-point
# exceptions. vistask never traps on them; the results are the same (not -ffast-math).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/tabletop_fast.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()
