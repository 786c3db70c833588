# Debian's libgmsh-dev ships gmsh.h and libgmsh.so but no CMake config: wrap them in an
# imported target, Gmsh::Gmsh.
find_path(GMSH_INCLUDE_DIR NAMES gmsh.h REQUIRED)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
if(NOT TARGET Gmsh::Gmsh)
  add_library(Gmsh::Gmsh UNKNOWN IMPORTED)
  set_target_properties(Gmsh::Gmsh PROPERTIES
    IMPORTED_LOCATION "${GMSH_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${GMSH_INCLUDE_DIR}")
endif()
message(STATUS "Gmsh: ${GMSH_LIBRARY}")
