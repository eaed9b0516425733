# Command-line tools: small programs over the library, for real images and files.
# Each tool's body is a library too: tests/tools runs it in forked children.
add_library(vistask_detect_tags_body STATIC vistask_detect_tags.cpp tag_decode_quality.cpp)
target_link_libraries(vistask_detect_tags_body PUBLIC vistask::perception CLI11::CLI11
                      PRIVATE PkgConfig::APRILTAG vistask_warnings)
target_include_directories(vistask_detect_tags_body PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(vistask_detect_tags vistask_detect_tags_main.cpp)
target_link_libraries(vistask_detect_tags PRIVATE vistask_detect_tags_body vistask_warnings)
install(TARGETS vistask_detect_tags RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_library(vistask_tabletop_pcd_body STATIC vistask_tabletop_pcd.cpp)
target_link_libraries(vistask_tabletop_pcd_body PUBLIC vistask::perception CLI11::CLI11
                      PRIVATE vistask_warnings)
target_include_directories(vistask_tabletop_pcd_body PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(vistask_tabletop_pcd vistask_tabletop_pcd_main.cpp)
target_link_libraries(vistask_tabletop_pcd PRIVATE vistask_tabletop_pcd_body vistask_warnings)
install(TARGETS vistask_tabletop_pcd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
