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
    test_quad_refinement.cpp
    test_image_io.cpp
    test_hand_eye.cpp
    test_registration.cpp
    test_dot_tracker.cpp
  # image_u8_destroy() is in apriltag-utils; libjpeg writes a progressive JPEG.
  LIBS vistask::perception vistask::robots vistask::vs visp_robot visp_io apriltag::apriltag apriltag::apriltag-utils
       JPEG::JPEG)
target_compile_definitions(test_perception PRIVATE
  VISTASK_VISP_IMAGES_DIR="${VISTASK_VISP_IMAGES_DIR}"
  VISTASK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
# Its own binary: test_tag_detector_allocations.cpp replaces the global operator new to
# count the allocations of TagDetector::detect.
vistask_add_test(test_tag_allocations
  SOURCES
    tag_render.cpp
    test_tag_detector_allocations.cpp
  LIBS vistask::perception vistask::robots visp_detection apriltag::apriltag apriltag::apriltag-utils)

# The adapter from tracked dots to tasks::Views that example 05 uses (header-only).
target_include_directories(test_perception PRIVATE ${PROJECT_SOURCE_DIR}/examples)

# The command-line tool on ViSP's sample photo (examples/tools/vistask_detect_tags.cpp), with
# the photo's camera (--sample-camera: the tool requires intrinsics).
set(apriltag_sample ${VISTASK_VISP_IMAGES_DIR}/AprilTag/AprilTag.pgm)
if(TARGET vistask_detect_tags AND EXISTS ${apriltag_sample})
  add_test(NAME tool_detect_tags_sample
           COMMAND vistask_detect_tags ${apriltag_sample} --family 36h11 --sample-camera
                   --tag-size 0.053)
  set_tests_properties(tool_detect_tags_sample PROPERTIES
    PASS_REGULAR_EXPRESSION "12 tags, ids: 8 9 10 11 12 13 14 15 16 17 18 19\n")
  # A 16h5 image read as 36h11: no tag, and still a success.
  set(other_family ${VISTASK_VISP_IMAGES_DIR}/AprilTag/benchmark/640x480/tag16_05_640x480.png)
  if(EXISTS ${other_family})
    add_test(NAME tool_detect_tags_no_tag
             COMMAND vistask_detect_tags ${other_family} --sample-camera)
    set_tests_properties(tool_detect_tags_no_tag PROPERTIES PASS_REGULAR_EXPRESSION "\nno tag\n")
  endif()
endif()
if(TARGET vistask_detect_tags)
  add_test(NAME tool_detect_tags_missing_file
           COMMAND vistask_detect_tags /nonexistent/image.pgm --sample-camera)
  set_tests_properties(tool_detect_tags_missing_file PROPERTIES WILL_FAIL TRUE)
endif()

# Organised clouds, PCD files and tabletop objects (a separate executable: PCL headers are
# slow to compile and only test_cloud.cpp includes them, through perception's private
# src/pcl_cloud.hpp).
vistask_add_test(test_tabletop
  SOURCES
    test_cloud.cpp
    test_pcd_io.cpp
    test_tabletop.cpp
    test_tabletop_textbook.cpp
  LIBS vistask::perception vistask::robots ${PCL_LIBRARIES})
target_include_directories(test_tabletop SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_include_directories(test_tabletop PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
target_compile_definitions(test_tabletop PRIVATE ${PCL_DEFINITIONS}
  VISTASK_PCD_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/pcd")

# The PCD tool (examples/tools/vistask_tabletop_pcd.cpp) on a cloud written by the test
# above: three boxes on a table seen from 45 degrees above (up_k = (0, -0.7071, -0.7071)).
if(TARGET vistask_tabletop_pcd)
  set(tabletop_pcd ${CMAKE_CURRENT_BINARY_DIR}/tabletop_fixture.pcd)
  add_test(NAME tool_tabletop_pcd_fixture
           COMMAND test_tabletop --gtest_filter=TabletopPcd.ARecordedSceneSegmentsLikeTheLiveCloud)
  set_tests_properties(tool_tabletop_pcd_fixture PROPERTIES
    ENVIRONMENT VISTASK_TABLETOP_PCD=${tabletop_pcd} FIXTURES_SETUP tabletop_pcd)
  foreach(path fast reference)
    set(extra "")
    if(path STREQUAL reference)
      set(extra --reference)
    endif()
    add_test(NAME tool_tabletop_pcd_${path}
             COMMAND vistask_tabletop_pcd ${tabletop_pcd} --up 0,-0.70710678,-0.70710678 ${extra})
    set_tests_properties(tool_tabletop_pcd_${path} PROPERTIES FIXTURES_REQUIRED tabletop_pcd
      PASS_REGULAR_EXPRESSION "status Ok\nplane: normal \\(-?0\\.000[0-9], -0\\.70[0-9]+, -0\\.70[0-9]+\\)[^\n]*\n3 objects\n")
  endforeach()
  # The default up (0, -1, 0) is 45 degrees off this table: no plane, still a success.
  add_test(NAME tool_tabletop_pcd_wrong_up COMMAND vistask_tabletop_pcd ${tabletop_pcd})
  set_tests_properties(tool_tabletop_pcd_wrong_up PROPERTIES FIXTURES_REQUIRED tabletop_pcd
    PASS_REGULAR_EXPRESSION "status NoPlane\n")
  add_test(NAME tool_tabletop_pcd_missing_file COMMAND vistask_tabletop_pcd /nonexistent/cloud.pcd)
  set_tests_properties(tool_tabletop_pcd_missing_file PROPERTIES WILL_FAIL TRUE)
  add_test(NAME tool_tabletop_pcd_missing_file_named COMMAND vistask_tabletop_pcd /nonexistent/cloud.pcd)
  set_tests_properties(tool_tabletop_pcd_missing_file_named PROPERTIES
    PASS_REGULAR_EXPRESSION "/nonexistent/cloud.pcd")
  add_test(NAME tool_tabletop_pcd_bad_option
           COMMAND vistask_tabletop_pcd ${tabletop_pcd} --threshold -1)
  set_tests_properties(tool_tabletop_pcd_bad_option PROPERTIES FIXTURES_REQUIRED tabletop_pcd
    WILL_FAIL TRUE)
  # base_height above min_height: the error names it.
  add_test(NAME tool_tabletop_pcd_bad_base_height
           COMMAND vistask_tabletop_pcd ${tabletop_pcd} --base-height 0.02)
  set_tests_properties(tool_tabletop_pcd_bad_base_height PROPERTIES
    FIXTURES_REQUIRED tabletop_pcd PASS_REGULAR_EXPRESSION "base_height[^\n]*0\.02")
endif()

# All 200 scenes through the PCL reference (test_tabletop's unit test runs a seeded
# subset of 25); one thread, as the benchmark.
add_test(NAME TabletopReference200Scenes
         COMMAND test_tabletop
                 --gtest_filter=TabletopAcceptance.ReferenceMeetsTheBarAndAgreesWithTheFastPath)
set_tests_properties(TabletopReference200Scenes PROPERTIES
  ENVIRONMENT "VISTASK_TABLETOP_REFERENCE_SCENES=200;OMP_NUM_THREADS=1" TIMEOUT 1500)

# Surface normals, the octree map with ray casting, snapping to objects: on analytic clouds
# with ground truth (surface_clouds.hpp) and on the simulated Kinect (vistask::robots).
vistask_add_test(test_surface
  SOURCES
    test_normals.cpp
    test_octree_map.cpp
    test_snapping.cpp
  LIBS vistask::perception vistask::robots)

# Its own binary: test_frame_allocations.cpp replaces malloc and its kin to count the
# allocations of a frame of the tabletop segmenter and the octree map.
vistask_add_test(test_frame_allocations
  SOURCES test_frame_allocations.cpp
  LIBS vistask::perception vistask::robots)
