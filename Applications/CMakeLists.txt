# hcsmooth: the smoother from the command line (see hcsmooth.cxx for the usage).
# hcsFileChecks.cxx and hcsVtuPreCheck.cxx are private helpers of the VTK module (hidden symbols): compiled in.
add_executable(hcsmooth hcsmooth.cxx "${PROJECT_SOURCE_DIR}/Filters/hcsFileChecks.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/hcsVtuPreCheck.cxx")
target_include_directories(hcsmooth PRIVATE "${PROJECT_SOURCE_DIR}/Filters")
target_link_libraries(hcsmooth PRIVATE
  HierarchicalCADSmoother::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOCore VTK::IOXML
  hcs_warnings)
install(TARGETS hcsmooth RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
