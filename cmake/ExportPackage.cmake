# find_package(HierarchicalCADSmoother) support, from the build tree and from an install.
# The VTK module's targets file is written by vtk_module_build; this adds the package config
# that finds ParaView's VTK first, then loads those targets.
include(CMakePackageConfigHelpers)
set(hcs_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/HierarchicalCADSmoother")
configure_package_config_file(cmake/HierarchicalCADSmootherConfig.cmake.in
  "${CMAKE_BINARY_DIR}/${hcs_cmake_dir}/HierarchicalCADSmootherConfig.cmake"
  INSTALL_DESTINATION "${hcs_cmake_dir}")
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/${hcs_cmake_dir}/HierarchicalCADSmootherConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMajorVersion)
install(FILES
  "${CMAKE_BINARY_DIR}/${hcs_cmake_dir}/HierarchicalCADSmootherConfig.cmake"
  "${CMAKE_BINARY_DIR}/${hcs_cmake_dir}/HierarchicalCADSmootherConfigVersion.cmake"
  DESTINATION "${hcs_cmake_dir}")
