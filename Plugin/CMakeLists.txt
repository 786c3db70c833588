# Every Plugin/*.xml is a server-manager XML of the plugin (one file per filter or reader).
file(GLOB hcs_plugin_xmls CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.xml")
list(SORT hcs_plugin_xmls)

# ---- help pages ("?" in the Properties panel) ------------------------------------------------
# ParaView turns the XML <Documentation> into one page per proxy (paraview_help/<group>.<name>.html:
# the description as one paragraph, then the property table). Help/<group>.<name>.html adds the
# sections plain XML text cannot hold (stages, arrays, an example, pictures); InsertHelpSections
# puts them after the description once ParaView has written the pages, before the pages are
# compiled into the plugin's Qt help. The pictures come from Documentation/pictures.
set(hcs_help_pages "${CMAKE_CURRENT_BINARY_DIR}/paraview_help")
set(hcs_help_pictures_dir "${CMAKE_CURRENT_BINARY_DIR}/help_pictures")
set(hcs_help_pictures gear_input.png gui_gear_smoothed.png gui_gear_history.png
  fig1_displacement.png)
set(hcs_help_picture_copies)
foreach(picture IN LISTS hcs_help_pictures)
  configure_file("${PROJECT_SOURCE_DIR}/Documentation/pictures/${picture}"
    "${hcs_help_pictures_dir}/${picture}" COPYONLY)
  list(APPEND hcs_help_picture_copies "${hcs_help_pictures_dir}/${picture}")
endforeach()
file(GLOB hcs_help_sections CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Help/*.html")
set(hcs_help_stamp "${CMAKE_CURRENT_BINARY_DIR}/hcs_help_sections.stamp")
add_custom_command(
  OUTPUT "${hcs_help_stamp}"
  COMMAND "${CMAKE_COMMAND}" "-Dpages_dir=${hcs_help_pages}"
          "-Dsections_dir=${CMAKE_CURRENT_SOURCE_DIR}/Help"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/InsertHelpSections.cmake"
  COMMAND "${CMAKE_COMMAND}" -E touch "${hcs_help_stamp}"
  # ParaView rewrites the pages (and this .xslt) whenever an XML changes.
  DEPENDS "${hcs_help_pages}/HierarchicalCADSmoother_doc.xslt" ${hcs_help_sections}
          ${hcs_help_picture_copies} "${CMAKE_CURRENT_SOURCE_DIR}/InsertHelpSections.cmake"
  COMMENT "Adding the hand-written sections to the plugin's help pages")

# ---- GUI behaviour (pqHierarchicalCADSmootherBehavior.h says what it does) ------------------
set(hcs_ui_interfaces)
set(hcs_ui_sources)
if(PARAVIEW_USE_QT AND TARGET ParaView::pqComponents)
  paraview_plugin_add_auto_start(
    CLASS_NAME pqHierarchicalCADSmootherBehavior
    INTERFACES hcs_ui_interfaces
    SOURCES hcs_ui_sources)
  # CAD Parametric Coordinates: an array selector with a "None" choice.
  paraview_plugin_add_property_widget(
    KIND WIDGET
    TYPE "hcs_optional_array_selector"
    CLASS_NAME pqOptionalArraySelectorWidget
    INTERFACES hcs_widget_interfaces
    SOURCES hcs_widget_sources)
  list(APPEND hcs_ui_interfaces ${hcs_widget_interfaces})
  list(APPEND hcs_ui_sources ${hcs_widget_sources})
  # The smoother's Last Run summary: wrapped text.
  paraview_plugin_add_property_widget(
    KIND WIDGET
    TYPE "hcs_run_summary"
    CLASS_NAME pqRunSummaryWidget
    INTERFACES hcs_widget_interfaces
    SOURCES hcs_widget_sources)
  list(APPEND hcs_ui_interfaces ${hcs_widget_interfaces})
  list(APPEND hcs_ui_sources ${hcs_widget_sources}
    pqRunSummaryWidget.cxx pqRunSummaryWidget.h
    pqHierarchicalCADSmootherBehavior.cxx pqHierarchicalCADSmootherBehavior.h
    pqOptionalArraySelectorWidget.cxx pqOptionalArraySelectorWidget.h)
endif()

paraview_add_plugin(HierarchicalCADSmoother
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES HierarchicalCADSmoother::Filters
  UI_INTERFACES ${hcs_ui_interfaces}
  SOURCES ${hcs_ui_sources}
  SERVER_MANAGER_XML ${hcs_plugin_xmls}
  XML_DOCUMENTATION ON
  DOCUMENTATION_DIR "${hcs_help_pictures_dir}"
  DOCUMENTATION_DEPENDENCIES "${hcs_help_stamp}")
if(hcs_ui_sources)
  target_link_libraries(HierarchicalCADSmoother PRIVATE
    ParaView::pqComponents ParaView::pqCore ParaView::RemotingViews hcs_warnings)
endif()
