# ViSP's dataset (Debian package visp-images-data); the tests that need it skip without it.
set(VISTASK_VISP_IMAGES_DIR "/usr/share/visp-images-data/ViSP-images" CACHE PATH
    "Folder of ViSP's test images (ViSP-images)")

if(NOT TARGET apriltag::apriltag)
  find_package(apriltag REQUIRED)
endif()

vistask_add_test(test_perception
  SOURCES
    tag_render.cpp
    test_tag_pose_choice.cpp
    test_tag_detector.cpp
    test_image_io.cpp
    test_hand_eye.cpp
    test_dot_tracker.cpp
  # image_u8_destroy() is in apriltag-utils.
  LIBS vistask::perception vistask::robots vistask::vs visp_robot visp_io apriltag::apriltag apriltag::apriltag-utils)
target_compile_definitions(test_perception PRIVATE
  VISTASK_VISP_IMAGES_DIR="${VISTASK_VISP_IMAGES_DIR}")

# The command-line tool on ViSP's sample photo (examples/tools/vistask_detect_tags.cpp).
set(apriltag_sample ${VISTASK_VISP_IMAGES_DIR}/AprilTag/AprilTag.pgm)
if(TARGET vistask_detect_tags AND EXISTS ${apriltag_sample})
  add_test(NAME tool_detect_tags_sample
           COMMAND vistask_detect_tags ${apriltag_sample} --family 36h11 --tag-size 0.053)
  set_tests_properties(tool_detect_tags_sample PROPERTIES
    PASS_REGULAR_EXPRESSION "12 tags, ids: 8 9 10 11 12 13 14 15 16 17 18 19\n")
  # A 16h5 image read as 36h11: no tag, and still a success.
  set(other_family ${VISTASK_VISP_IMAGES_DIR}/AprilTag/benchmark/640x480/tag16_05_640x480.png)
  if(EXISTS ${other_family})
    add_test(NAME tool_detect_tags_no_tag COMMAND vistask_detect_tags ${other_family})
    set_tests_properties(tool_detect_tags_no_tag PROPERTIES PASS_REGULAR_EXPRESSION "\nno tag\n")
  endif()
endif()
if(TARGET vistask_detect_tags)
  add_test(NAME tool_detect_tags_missing_file COMMAND vistask_detect_tags /nonexistent/image.pgm)
  set_tests_properties(tool_detect_tags_missing_file PROPERTIES WILL_FAIL TRUE)
endif()

# Organised clouds, PCD files and tabletop objects (a separate executable: PCL headers are
# slow to compile and only test_cloud.cpp includes them, through pcl_cloud.hpp).
vistask_add_test(test_tabletop
  SOURCES
    test_cloud.cpp
    test_pcd_io.cpp
    test_tabletop.cpp
  LIBS vistask::perception vistask::robots ${PCL_LIBRARIES})
target_include_directories(test_tabletop SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(test_tabletop PRIVATE ${PCL_DEFINITIONS})
