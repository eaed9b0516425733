# vistask_add_module(<module> [INTERFACE] [SOURCES ...] [PUBLIC ...] [PRIVATE ...])
# One module = one library vistask_<module>, exported as vistask::<module>, with its public
# headers under <module>/include/vistask/<module>/ and the project's warnings on its own
# sources only. INTERFACE makes a header-only module (no SOURCES, no PRIVATE; PUBLIC links
# become its interface). Each module has its own export set and targets file,
# vistask_<module>Targets.cmake, so that find_package(vistask COMPONENTS ...) loads a
# component's target without the others' (cmake/vistaskConfig.cmake.in).
function(vistask_add_module module)
  cmake_parse_arguments(M "INTERFACE" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target vistask_${module})
  if(M_INTERFACE)
    if(M_SOURCES OR M_PRIVATE)
      message(FATAL_ERROR "vistask_add_module(${module} INTERFACE): a header-only module has "
                          "no SOURCES and no PRIVATE links")
    endif()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} ${M_SOURCES})
    set(scope PUBLIC)
    set_target_properties(${target} PROPERTIES OUTPUT_NAME ${target})
  endif()
  add_library(vistask::${module} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${module})
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(M_INTERFACE)
    target_link_libraries(${target} INTERFACE ${M_PUBLIC})
  else()
    target_link_libraries(${target} PUBLIC ${M_PUBLIC}
                          PRIVATE ${M_PRIVATE} $<BUILD_INTERFACE:vistask_warnings>)
  endif()
  install(TARGETS ${target} EXPORT vistask_${module}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT vistask_${module}Targets NAMESPACE vistask::
    FILE vistask_${module}Targets.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vistask)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
