# Dependencies of the core modules. Every one is a Debian 12 package installed by
# scripts/install-deps.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()
find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_robot visp_vs visp_io visp_gui visp_detection visp_blob visp_vision)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(PkgConfig REQUIRED)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
# Image decoding in perception's bounded reader (image_io.cpp), with its own error handlers.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)

# Point clouds (perception only, included from its .cpp files). Debian's VTK config names
# a missing MPI target and nothing here needs VTK, so PCL is found without it.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters sample_consensus segmentation surface features)
find_package(octomap 1.9 REQUIRED)

# Rigid-body dynamics and contact (robots/dynamics only, included from its .cpp files).
find_package(DART 6.12 REQUIRED COMPONENTS dart CONFIG)
# URDF files (robots/dynamics/src/urdf_model.cpp), read directly for errors with line numbers.
find_package(tinyxml2 REQUIRED CONFIG)
