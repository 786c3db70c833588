# Every Plugin/*.xml is a server-manager XML of the plugin (one file per filter or reader).
file(GLOB hcs_plugin_xmls CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.xml")
list(SORT hcs_plugin_xmls)
paraview_add_plugin(HierarchicalCADSmoother
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES HierarchicalCADSmoother::Filters
  SERVER_MANAGER_XML ${hcs_plugin_xmls}
  XML_DOCUMENTATION OFF)
