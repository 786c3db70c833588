# hcsmooth: the smoother from the command line (see hcsmooth.cxx for the usage).
add_executable(hcsmooth hcsmooth.cxx)
target_link_libraries(hcsmooth PRIVATE
  HierarchicalCADSmoother::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOCore VTK::IOXML
  hcs_warnings)
install(TARGETS hcsmooth RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
