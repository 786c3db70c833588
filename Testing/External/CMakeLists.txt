# Builds a tiny VTK C++ program outside this tree against the exported package of the build tree,
# then runs it: proves find_package(HierarchicalCADSmoother) works for downstream pipelines.
add_test(NAME External.FindPackageConsumer
  COMMAND "${CMAKE_CTEST_COMMAND}"
    --build-and-test "${CMAKE_CURRENT_SOURCE_DIR}/consumer" "${CMAKE_CURRENT_BINARY_DIR}/consumer"
    --build-generator "${CMAKE_GENERATOR}"
    --build-options
      "-DHierarchicalCADSmoother_DIR=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/cmake/HierarchicalCADSmoother"
      "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
    --test-command consumer)
set_tests_properties(External.FindPackageConsumer PROPERTIES LABELS External TIMEOUT 600)
