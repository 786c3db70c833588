# GUI/*.xml: ParaView XML test scripts, played by the real paraview client under Xvfb: they click
# the menus, the file dialog and Apply, check widgets (pqcheck) and compare views with the
# baselines in Documentation/pictures (pqcompareview). ParaView 5.11 reports a failed comparison
# but goes on and exits 0, so the output is searched for its failure messages too.
find_program(HCS_PARAVIEW paraview HINTS ${ParaView_PREFIX_PATH}/bin)
find_program(HCS_XVFB_RUN xvfb-run)
if(NOT HCS_PARAVIEW OR NOT HCS_XVFB_RUN OR NOT TARGET HierarchicalCADSmoother)
  message(STATUS "GUI tests skipped: needs paraview, xvfb-run and the plugin")
  return()
endif()

set(hcs_gui_output "${CMAKE_BINARY_DIR}/Testing/Temporary/GUI")
file(MAKE_DIRECTORY "${hcs_gui_output}/home")
file(GLOB hcs_gui_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.xml")
foreach(script IN LISTS hcs_gui_tests)
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME GUI.${name}
    COMMAND ${HCS_XVFB_RUN} -a -s "-screen 0 1600x1000x24"
      ${HCS_PARAVIEW} --dr
        "--data-directory=${PROJECT_SOURCE_DIR}/Data"
        "--baseline-directory=${PROJECT_SOURCE_DIR}/Documentation/pictures"
        "--test-directory=${hcs_gui_output}"
        "--test-script=${script}" --exit)
  set_tests_properties(GUI.${name} PROPERTIES
    LABELS GUI
    TIMEOUT 600
    # The plugin from this build, and no user settings in or out.
    ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:HierarchicalCADSmoother>;HOME=${hcs_gui_output}/home"
    FAIL_REGULAR_EXPRESSION "The following event FAILED;Couldn't find object;Loguru caught a signal")
endforeach()
