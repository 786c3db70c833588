# hcs_core: plain C++17 + Eigen. No VTK, no OpenCASCADE. Every .cxx in this folder is part of it.
file(GLOB hcs_core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cxx")
file(GLOB hcs_core_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
add_library(hcs_core STATIC ${hcs_core_sources} ${hcs_core_headers})
target_include_directories(hcs_core PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(hcs_core PUBLIC Eigen3::Eigen TBB::tbb PRIVATE hcs_warnings hcs_pedantic)
set_target_properties(hcs_core PROPERTIES LINKER_LANGUAGE CXX)
# Linked into the shared VTK module, whose API is its VTK classes only (see the top CMakeLists).
set_target_properties(hcs_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
