# The thin VTK layer: every vtk*.cxx in this folder is a class of HierarchicalCADSmoother::Filters;
# every hcs*.cxx is a private helper of those classes (array conversion and the like).
file(GLOB hcs_vtk_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/vtk*.cxx")
set(hcs_vtk_classes)
foreach(source IN LISTS hcs_vtk_sources)
  get_filename_component(class "${source}" NAME_WE)
  list(APPEND hcs_vtk_classes "${class}")
endforeach()
list(SORT hcs_vtk_classes)
file(GLOB hcs_private_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hcs*.cxx")
file(GLOB hcs_private_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hcs*.h")

vtk_module_add_module(HierarchicalCADSmoother::Filters
  CLASSES ${hcs_vtk_classes}
  SOURCES ${hcs_private_sources}
  PRIVATE_HEADERS ${hcs_private_headers})
vtk_module_link(HierarchicalCADSmoother::Filters PRIVATE
  "$<BUILD_INTERFACE:hcs_core>" "$<BUILD_INTERFACE:hcs_cad>" Gmsh::Gmsh "$<BUILD_INTERFACE:hcs_warnings>")
