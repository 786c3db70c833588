# hcs_cad: the OpenCASCADE model behind hcs::GeometryModel. Every .cxx in this folder is part of it.
file(GLOB hcs_cad_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cxx")
file(GLOB hcs_cad_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
add_library(hcs_cad STATIC ${hcs_cad_sources} ${hcs_cad_headers})
set_target_properties(hcs_cad PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(hcs_cad PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_include_directories(hcs_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(hcs_cad
  PUBLIC hcs_core
  PRIVATE hcs_warnings hcs_pedantic TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo
          TKShHealing TKXSBase TKSTEP TKIGES TKPrim TKBool TKBO)
# Linked into the shared VTK module, whose API is its VTK classes only (see the top CMakeLists).
set_target_properties(hcs_cad PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
