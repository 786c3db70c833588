cmake_minimum_required(VERSION 3.16)
project(HierarchicalCADSmoother VERSION 0.1.0 LANGUAGES C CXX)

# Untangles and smooths finite-element meshes while boundary nodes slide on the CAD model.
# Layers: Filters/Core (C++17 + Eigen), Filters/CAD (OpenCASCADE + Gmsh), Filters (thin VTK
# classes), Plugin (ParaView), Testing.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The VTK module and the plugin are shared libraries; hcs_core and hcs_cad stay static (see below).
set(BUILD_SHARED_LIBS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

option(HCS_BUILD_TESTING "Build the tests" ON)
option(HCS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(HCS_BUILD_PARAVIEW_PLUGIN "Build the ParaView plugin" ON)
# Core-only builds need nothing but Eigen and GoogleTest: quick iteration on Filters/Core.
option(HCS_CORE_ONLY "Build only Filters/Core and its tests" OFF)

# Sanitizer builds (Scripts/sanitize; see Documentation/robustness.md): every
# target of the project is compiled and linked with -fsanitize=<HCS_SANITIZE>, e.g.
# "address,undefined" or "thread". Any report is fatal (-fno-sanitize-recover=all); the test
# executables carry their sanitizer options (Testing/Sanitizers).
set(HCS_SANITIZE "" CACHE STRING "Sanitizers to build with (address,undefined or thread), or empty")
if(HCS_SANITIZE)
  add_compile_options(-fsanitize=${HCS_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${HCS_SANITIZE})
  if(HCS_SANITIZE MATCHES "thread")
    # TSan cannot see the synchronization inside the uninstrumented libtbb.so: the core's
    # parallel loop runs on std::thread instead (Filters/Core/hcsParallelThreads.h).
    add_compile_definitions(HCS_PARALLEL_STD_THREADS)
  endif()
endif()

# Warnings apply to the project's own code only (targets add this interface library).
add_library(hcs_warnings INTERFACE)
target_compile_options(hcs_warnings INTERFACE -Wall -Wextra -Wshadow)
# VTK's class macros (vtkTypeMacro(...);) trip -Wpedantic, so only the VTK-free layers use it.
add_library(hcs_pedantic INTERFACE)
target_compile_options(hcs_pedantic INTERFACE -Wpedantic)

# ---- dependencies ----------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED) # oneTBB: the parallel interior-node stage of the core
if(HCS_CORE_ONLY)
  add_subdirectory(Filters/Core)
  if(HCS_BUILD_TESTING)
    include(CTest)
    add_subdirectory(Testing)
  endif()
  return()
endif()
find_package(OpenCASCADE REQUIRED)
include(cmake/FindGmshLibrary.cmake)

# ParaView's CMake config asks for MPI's C component before it is found.
find_package(MPI COMPONENTS C)
find_package(ParaView 5.10 REQUIRED COMPONENTS
  VTKExtensionsCore RemotingCore RemotingServerManager
  # The plugin's GUI part (Plugin/pq*.h).
  OPTIONAL_COMPONENTS Python pqCore pqComponents)
if(TARGET ParaView::pqComponents)
  # ParaView's config does not ask VTK for the modules its Qt libraries link to; naming them
  # makes VTK find their third-party packages (Qt5 OpenGL, GLEW, X11, HDF5, LibXml2, NetCDF,
  # Boost), whose imported targets the link needs.
  find_package(VTK REQUIRED COMPONENTS
    GUISupportQt RenderingOpenGL2 RenderingUI hdf5 libxml2 netcdf xdmf3)
endif()
find_package(Python3 COMPONENTS Interpreter Development)

# ---- libraries -------------------------------------------------------------------------------
add_subdirectory(Filters/Core)
add_subdirectory(Filters/CAD)

set(hcs_python_package "hierarchicalcadsmoother")
set(hcs_python_destination "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")

vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  REQUEST_MODULES HierarchicalCADSmoother::Filters
  PROVIDES_MODULES hcs_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${hcs_modules}
  INSTALL_EXPORT HierarchicalCADSmootherModules
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/HierarchicalCADSmoother"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/HierarchicalCADSmoother"
  VERSION "${PROJECT_VERSION}"
  SOVERSION 0)
# Only the VTK classes (HCSFILTERS_EXPORT) leave libhcsFilters.so: hcs_core, hcs_cad and the
# private helpers are compiled with hidden visibility, so their Eigen, TBB and OpenCASCADE template
# instances are not exported either. Exported, libgmsh's own Eigen calls bound to our copies (an ODR
# hazard, and a bad free under ASan). Testing/Python/py_exported_symbols.py checks the list.
get_target_property(hcs_filters_target HierarchicalCADSmoother::Filters ALIASED_TARGET)
set_target_properties(${hcs_filters_target} PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

vtk_module_wrap_python(
  MODULES ${hcs_modules}
  TARGET HierarchicalCADSmoother::PythonModules
  WRAPPED_MODULES hcs_wrapped_modules
  PYTHON_PACKAGE "${hcs_python_package}"
  MODULE_DESTINATION "${hcs_python_destination}"
  INSTALL_EXPORT HierarchicalCADSmootherPython
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/HierarchicalCADSmoother"
  BUILD_STATIC OFF)
# The package's __init__.py imports every wrapped class so users write
# `from hierarchicalcadsmoother import vtkHierarchicalCADSmoother`.
configure_file(Filters/python/__init__.py.in
  "${CMAKE_BINARY_DIR}/${hcs_python_destination}/${hcs_python_package}/__init__.py" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/${hcs_python_destination}/${hcs_python_package}/__init__.py"
  DESTINATION "${hcs_python_destination}/${hcs_python_package}")

add_subdirectory(Applications)

if(HCS_BUILD_PARAVIEW_PLUGIN)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS hcs_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  # The plugin lands in build/lib/paraview-plugins/HierarchicalCADSmoother/.
  paraview_plugin_build(
    PLUGINS ${hcs_plugins}
    TARGET HierarchicalCADSmoother::Plugins
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-plugins"
    INSTALL_EXPORT HierarchicalCADSmootherPlugins
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/HierarchicalCADSmoother"
    ADD_INSTALL_RPATHS ON)
endif()

include(cmake/ExportPackage.cmake)

if(HCS_BUILD_TESTING)
  include(CTest)
  enable_testing()
  add_subdirectory(Testing)
endif()
