# Test layout: drop a file in the right folder and it becomes a test.
#   Core/Test*.cxx       GoogleTest, links hcs_core
#   CAD/Test*.cxx        GoogleTest, links hcs_cad (OpenCASCADE)
#   VTK/Test*.cxx        GoogleTest, links the VTK module
#   Python/pv_*.py       run by pvpython with the plugin path in HCS_PLUGIN
#   Python/py_*.py       run by /usr/bin/python3 with the build's PYTHONPATH
#   Benchmarks/Bench*.cxx  Google Benchmark programs: built, never timed by CTest
#   GUI/*.xml            ParaView GUI test scripts (GUI/CMakeLists.txt)
find_package(GTest REQUIRED)
include(GoogleTest)

set(hcs_data_dir "${PROJECT_SOURCE_DIR}/Data")
set(hcs_test_output_dir "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${hcs_test_output_dir}")

# The label `fast`: the C++ tests of Core, CAD and VTK that need neither pvpython nor a GUI,
# except the whole-model smoother regressions and the tangled high-order meshes below (minutes
# each, in Release); the sanitizer build
# (Scripts/sanitize) builds only these (target hcs_fast_tests) and runs `ctest -L fast`.
set(hcs_slow_gtests TestSmootherGear TestSmootherPropeller TestHierarchicalSmootherLagrange
  TestHighOrderGearPropeller TestHighOrderToyBlock)
add_custom_target(hcs_fast_tests)

function(hcs_add_gtests folder)
  file(GLOB tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/Test*.cxx")
  foreach(source IN LISTS tests)
    get_filename_component(name "${source}" NAME_WE)
    add_executable(${name} "${source}")
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main hcs_warnings)
    target_compile_definitions(${name} PRIVATE
      HCS_DATA_DIR="${hcs_data_dir}" HCS_TEST_OUTPUT_DIR="${hcs_test_output_dir}"
      HCS_TESTING_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/Data")
    if(HCS_SANITIZE)
      target_sources(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Sanitizers/hcsSanitizerOptions.cxx")
      target_compile_definitions(${name} PRIVATE
        HCS_LSAN_SUPPRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/Sanitizers/lsan.supp"
        HCS_TSAN_SUPPRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/Sanitizers/tsan.supp")
    endif()
    gtest_discover_tests(${name} TEST_PREFIX "${folder}." DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS ${folder})
    if(NOT name IN_LIST hcs_slow_gtests)
      add_dependencies(hcs_fast_tests ${name})
      # gtest_discover_tests (CMake 3.25) writes a list-valued property unquoted: LABELS "A;B"
      # would become LABELS A plus a property B. The second label is set by a script CTest runs
      # after the discovered tests are defined (their names are in ${name}_TESTS).
      set(label_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_fast_label.cmake")
      file(WRITE "${label_script}" "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} "
        "PROPERTIES LABELS \"${folder};fast\")\nendif()\n")
      set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_script}")
    endif()
  endforeach()
endfunction()

hcs_add_gtests(Core hcs_core)
if(HCS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/Bench*.cxx")
  foreach(source IN LISTS benches)
    get_filename_component(name "${source}" NAME_WE)
    add_executable(${name} "${source}")
    target_link_libraries(${name} PRIVATE hcs_core benchmark::benchmark hcs_warnings)
    if(TARGET hcs_cad)
      # The CAD benchmarks build their test models with gmsh (Testing/CAD/hcsCADTestModels.h).
      target_link_libraries(${name} PRIVATE hcs_cad Gmsh::Gmsh)
    endif()
    target_compile_definitions(${name} PRIVATE
      HCS_DATA_DIR="${hcs_data_dir}" HCS_TEST_OUTPUT_DIR="${hcs_test_output_dir}")
  endforeach()
endif()

if(HCS_CORE_ONLY)
  return()
endif()
hcs_add_gtests(CAD hcs_cad Gmsh::Gmsh)
hcs_add_gtests(VTK HierarchicalCADSmoother::Filters hcs_core hcs_cad Gmsh::Gmsh VTK::CommonCore VTK::CommonDataModel
  VTK::CommonExecutionModel VTK::FiltersVerdict VTK::FiltersCore VTK::FiltersGeneral
  VTK::IOXML VTK::IOLegacy
  # The smoother tests check node positions with OpenCASCADE directly (independently of hcs_cad).
  TKernel TKMath TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo TKShHealing TKXSBase TKSTEP)
file(GLOB hcs_vtk_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/VTK/Test*.cxx")
foreach(source IN LISTS hcs_vtk_tests)
  get_filename_component(name "${source}" NAME_WE)
  target_include_directories(${name} SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
endforeach()
# The reader test checks the pre-scan's element table, the Lagrange test the grid conversion and
# the run-summary test the node motion and run summary: private parts of the module (hidden
# symbols), so they compile those files in.
target_sources(TestGmshCADMeshReader PRIVATE "${PROJECT_SOURCE_DIR}/Filters/hcsMshElementTypes.cxx")
target_include_directories(TestGmshCADMeshReader PRIVATE "${PROJECT_SOURCE_DIR}/Filters")
target_sources(TestLagrangeCells PRIVATE "${PROJECT_SOURCE_DIR}/Filters/hcsGridConversion.cxx")
target_include_directories(TestLagrangeCells PRIVATE "${PROJECT_SOURCE_DIR}/Filters")
target_sources(TestRunSummary PRIVATE "${PROJECT_SOURCE_DIR}/Filters/hcsNodeMotion.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/hcsRunSummary.cxx")
target_include_directories(TestRunSummary PRIVATE "${PROJECT_SOURCE_DIR}/Filters")

# ---- Python tests ----------------------------------------------------------------------------
set(hcs_pythonpath "${CMAKE_BINARY_DIR}/${hcs_python_destination}")
find_program(HCS_PVPYTHON pvpython HINTS ${ParaView_PREFIX_PATH}/bin)
file(GLOB pv_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/pv_*.py")
file(GLOB py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/py_*.py")
set(hcs_py_env
  "HCS_DATA_DIR=${hcs_data_dir}"
  "HCS_TEST_OUTPUT_DIR=${hcs_test_output_dir}"
  "HCS_BINARY_DIR=${CMAKE_BINARY_DIR}"
  "HCS_PLUGIN=$<$<TARGET_EXISTS:HierarchicalCADSmoother>:$<TARGET_FILE:HierarchicalCADSmoother>>")
foreach(script IN LISTS pv_tests)
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME Python.${name} COMMAND ${HCS_PVPYTHON} --force-offscreen-rendering "${script}")
  set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${hcs_py_env}" LABELS Python)
endforeach()
foreach(script IN LISTS py_tests)
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME Python.${name} COMMAND /usr/bin/python3 "${script}")
  set_tests_properties(Python.${name} PROPERTIES
    ENVIRONMENT "${hcs_py_env};PYTHONPATH=${hcs_pythonpath}" LABELS Python)
endforeach()

# Python/mpi_*.py: pvbatch --symmetric under MPI (OpenMPI; root allowed for CI boxes, more ranks
# than cores allowed, no binding: OpenMPI binds each of 2 ranks to one core, and TBB inside a rank
# bound to one core runs NumberOfThreads = 2 on one thread, so threads in ranks went untested). A script's first line "# ranks: 1 2 3 4" lists the process counts it runs
# with (one test Python.<name>.np<N> each; default 2). mpi_serial_reference.py (python3, no MPI)
# writes the serial results the others compare with: a fixture they require.
find_program(HCS_PVBATCH pvbatch HINTS ${ParaView_PREFIX_PATH}/bin)
file(GLOB mpi_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/mpi_*.py")
list(REMOVE_ITEM mpi_tests "${CMAKE_CURRENT_SOURCE_DIR}/Python/mpi_serial_reference.py")
if(HCS_PVBATCH AND MPIEXEC_EXECUTABLE)
  add_test(NAME Python.mpi_serial_reference
    COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/Python/mpi_serial_reference.py")
  set_tests_properties(Python.mpi_serial_reference PROPERTIES
    ENVIRONMENT "${hcs_py_env};PYTHONPATH=${hcs_pythonpath}" LABELS Python
    FIXTURES_SETUP hcs_mpi_reference TIMEOUT 1200)
  foreach(script IN LISTS mpi_tests)
    get_filename_component(name "${script}" NAME_WE)
    file(STRINGS "${script}" rank_line LIMIT_COUNT 1 REGEX "^# ranks:")
    set(rank_counts 2)
    if(rank_line)
      string(REGEX REPLACE "^# ranks:[ ]*" "" rank_counts "${rank_line}")
      separate_arguments(rank_counts)
    endif()
    foreach(ranks IN LISTS rank_counts)
      add_test(NAME Python.${name}.np${ranks} COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root
        --oversubscribe --bind-to none -np ${ranks} ${HCS_PVBATCH} --symmetric --force-offscreen-rendering
        "${script}")
      set_tests_properties(Python.${name}.np${ranks} PROPERTIES
        ENVIRONMENT "${hcs_py_env};PYTHONPATH=${hcs_pythonpath}"
        LABELS Python TIMEOUT 1200 FIXTURES_REQUIRED hcs_mpi_reference)
    endforeach()
  endforeach()
endif()

# Python/client_*.py: pvpython clients that start their own `mpiexec pvserver` and Connect().
find_program(HCS_PVSERVER pvserver HINTS ${ParaView_PREFIX_PATH}/bin)
file(GLOB client_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/client_*.py")
if(HCS_PVSERVER AND HCS_PVBATCH AND MPIEXEC_EXECUTABLE)
  foreach(script IN LISTS client_tests)
    get_filename_component(name "${script}" NAME_WE)
    add_test(NAME Python.${name} COMMAND ${HCS_PVPYTHON} --force-offscreen-rendering "${script}")
    set_tests_properties(Python.${name} PROPERTIES
      ENVIRONMENT "${hcs_py_env};HCS_MPIEXEC=${MPIEXEC_EXECUTABLE};HCS_PVSERVER=${HCS_PVSERVER}"
      LABELS Python TIMEOUT 900 FIXTURES_REQUIRED hcs_mpi_reference)
  endforeach()
endif()

add_subdirectory(External)
add_subdirectory(Fuzz)
add_subdirectory(GUI)
