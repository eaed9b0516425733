# Command-line tools: small programs over the library, for real images and files.
add_executable(vistask_detect_tags vistask_detect_tags.cpp)
target_link_libraries(vistask_detect_tags PRIVATE vistask::perception CLI11::CLI11 vistask_warnings)
install(TARGETS vistask_detect_tags RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_executable(vistask_tabletop_pcd vistask_tabletop_pcd.cpp)
target_link_libraries(vistask_tabletop_pcd PRIVATE vistask::perception CLI11::CLI11 vistask_warnings)
install(TARGETS vistask_tabletop_pcd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
