# The fork server of the input fuzzer (fuzz_inputs.py --fork-server): hcsmooth's main() run in a
# forked child per mutant, without paying the dynamic loader for each. Not a test by itself.
# hcsFileChecks.cxx and hcsVtuPreCheck.cxx: private helpers of the VTK module, compiled in as
# in hcsmooth.
add_executable(hcsmoothForkServer hcsmoothForkServer.cxx hcsmoothAsFunction.cxx
  "${PROJECT_SOURCE_DIR}/Filters/hcsFileChecks.cxx" "${PROJECT_SOURCE_DIR}/Filters/hcsVtuPreCheck.cxx")
target_include_directories(hcsmoothForkServer PRIVATE "${PROJECT_SOURCE_DIR}/Applications"
  "${PROJECT_SOURCE_DIR}/Filters")
target_link_libraries(hcsmoothForkServer PRIVATE
  HierarchicalCADSmoother::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOCore VTK::IOXML
  hcs_warnings)
