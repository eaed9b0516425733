find_package(benchmark REQUIRED)

# Benchmarks are programs, not ctest tests: run them by hand (see docs/performance.md).
function(vistask_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark vistask_warnings)
endfunction()

vistask_add_benchmark(bench_uvs_step SOURCES bench_uvs_step.cpp LIBS vistask::vs visp_vs)
vistask_add_benchmark(bench_hexagon_montecarlo SOURCES bench_hexagon_montecarlo.cpp
  LIBS vistask_test_support)
vistask_add_benchmark(bench_render SOURCES bench_render.cpp LIBS vistask::robots)
vistask_add_benchmark(bench_tag_detection SOURCES bench_tag_detection.cpp LIBS vistask::perception vistask::robots)
vistask_add_benchmark(bench_rgbd_render SOURCES bench_rgbd_render.cpp LIBS vistask::robots)
vistask_add_benchmark(bench_tabletop SOURCES bench_tabletop.cpp
  LIBS vistask::perception vistask::robots ${PCL_LIBRARIES})
# The conversion to PCL it times is perception's private src/pcl_cloud.hpp.
target_include_directories(bench_tabletop SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_include_directories(bench_tabletop PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
target_compile_definitions(bench_tabletop PRIVATE ${PCL_DEFINITIONS})
vistask_add_benchmark(bench_normals SOURCES bench_normals.cpp LIBS vistask::perception vistask::robots)
vistask_add_benchmark(bench_octree SOURCES bench_octree.cpp LIBS vistask::perception vistask::robots)
vistask_add_benchmark(bench_pointing SOURCES bench_pointing.cpp
  LIBS vistask::interfaces vistask::robots)
vistask_add_benchmark(bench_dynamics SOURCES bench_dynamics.cpp LIBS vistask::dynamics)

# bench_tag_detection reads ViSP's AprilTag.pgm (package visp-images-data).
target_compile_definitions(bench_tag_detection PRIVATE
  VISTASK_VISP_IMAGES_DIR="/usr/share/visp-images-data/ViSP-images")
