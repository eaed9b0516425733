cmake_minimum_required(VERSION 3.16)
project(vistask VERSION 0.1.0 LANGUAGES CXX)

# Options are on by default only for the top-level project, so that vistask can be used
# as a subproject without building its tests and examples.
set(VISTASK_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(VISTASK_TOP_LEVEL ON)
endif()
option(VISTASK_BUILD_TESTS "Build the unit tests" ${VISTASK_TOP_LEVEL})
option(VISTASK_BUILD_BENCHMARKS "Build the benchmarks in tests/bench" ${VISTASK_TOP_LEVEL})
option(VISTASK_BUILD_EXAMPLES "Build the examples" ${VISTASK_TOP_LEVEL})
option(VISTASK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets (tests/fuzz); needs clang. Builds only the libraries they link, with
# the fuzzer's coverage instrumentation and ASan/UBSan, and nothing else.
option(VISTASK_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(VISTASK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VISTASK_FUZZ=ON needs clang (-DCMAKE_CXX_COMPILER=clang++), not "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(VISTASK_SANITIZE)
    message(FATAL_ERROR "VISTASK_FUZZ=ON already builds with ASan and UBSan; leave "
                        "VISTASK_SANITIZE off")
  endif()
  set(VISTASK_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(VISTASK_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  set(VISTASK_BUILD_EXAMPLES OFF CACHE BOOL "" FORCE)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(cmake/VistaskDependencies.cmake)
include(cmake/VistaskModule.cmake)

# Warnings and sanitizers apply to vistask's own targets only, never to users' builds.
add_library(vistask_warnings INTERFACE)
target_compile_options(vistask_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
if(VISTASK_SANITIZE)
  # nonnull-attribute is left out: ViSP 3.5's vpArray2D copy constructor calls
  # memcpy(NULL, NULL, 0) whenever an empty vpColVector or vpMatrix is copied.
  set(VISTASK_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize=nonnull-attribute)
  target_compile_options(vistask_warnings INTERFACE ${VISTASK_SANITIZE_FLAGS}
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(vistask_warnings INTERFACE ${VISTASK_SANITIZE_FLAGS})
  # Under ASan, Eigen 3.4 stops trusting malloc's 16-byte alignment (it tests
  # __SANITIZE_ADDRESS__) and offsets its blocks, while PCL's libraries, built without
  # ASan, free the point vectors they resize with plain free(): a bad free in
  # pcl::ConvexHull. Keep Eigen's allocation ABI the same as PCL's.
  target_compile_definitions(vistask_warnings INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(VISTASK_FUZZ)
  # The libraries get the coverage instrumentation without libFuzzer's main; the targets
  # (tests/fuzz) link with -fsanitize=fuzzer. nonnull-attribute and Eigen's alignment as
  # for VISTASK_SANITIZE above.
  set(VISTASK_FUZZ_SANITIZERS address,undefined -fno-sanitize=nonnull-attribute)
  target_compile_options(vistask_warnings INTERFACE
    -fsanitize=fuzzer-no-link,${VISTASK_FUZZ_SANITIZERS}
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_compile_definitions(vistask_warnings INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

add_subdirectory(core)
add_subdirectory(tasks)
add_subdirectory(vs)
add_subdirectory(report)
add_subdirectory(robots)
add_subdirectory(perception)
add_subdirectory(interfaces)
add_subdirectory(config)

if(VISTASK_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(VISTASK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VISTASK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---- install and package config: find_package(vistask [COMPONENTS ...]) ----
# Each module installs its own targets file (cmake/VistaskModule.cmake); the config loads
# those of the asked components and finds only their dependencies.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vistaskConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vistaskConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vistask)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vistaskConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vistaskConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/vistaskConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vistask)
