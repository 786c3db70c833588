<?xml version="1.0" ?>
<!-- The smoother in the ParaView GUI, as a user drives it (Testing/GUI/CMakeLists.txt runs it).
     A failed or unmatched event prints "The following event FAILED" or stops the test: CTest
     fails on either. Baselines: Documentation/pictures ($PARAVIEW_TEST_BASELINE_DIR). -->
<pqevents>
  <!-- File > Open the randomized gear, through the file dialog; the reader gets no CAD file. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_File" />
  <pqevent object="pqClientMainWindow/menubar/menu_File" command="activate" arguments="actionFileOpen" />
  <pqevent object="pqClientMainWindow/FileOpenDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/gear_half_randomized.msh" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- Filters > Mesh Quality > Hierarchical CAD Smoother, Apply: no CAD file anywhere. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Mesh Quality" command="activate" arguments="HierarchicalCADSmoother" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="500" />
  <!-- The panel says it failed, Apply is offered again, no view was added (one frame), and
       the input is shown again. -->
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/LastRunSummary/Summary" property="text" arguments="The last run failed: the Output Messages say why." />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" property="enabled" arguments="true" />
  <pqcheck object="pqClientMainWindow/centralwidget/MultiViewWidget/CoreWidget/qt_tabwidget_stackedwidget/MultiViewWidget1/Container/Frame.0" property="visible" arguments="true" />
  <pqcompareview object="pqClientMainWindow/centralwidget/MultiViewWidget/CoreWidget/qt_tabwidget_stackedwidget/MultiViewWidget1/Container/Frame.0/CentralWidgetFrame/Viewport" baseline="$PARAVIEW_TEST_BASELINE_DIR/gui_gear_missing_cad.png" threshold="5" width="480" height="320" />

  <!-- The advanced panel (gear button): the array selectors show the arrays' names. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/CADEntityDimension/ComboBox" property="currentText" arguments="CADEntityDimension" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/CADEntityTag/ComboBox" property="currentText" arguments="CADEntityTag" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/CADParametricCoordinates/ComboBox" property="currentText" arguments="CADParametricCoordinates" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="false" />

  <!-- The CAD file, Apply: the gear is untangled, coloured by Quality; the history is a chart
       next to it. -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/CADFileName/FileChooser/FileLineEdit" command="set_string" arguments="$PARAVIEW_DATA_ROOT/gear_half.step" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow" command="process_events" arguments="500" />
  <pqcheck object="pqClientMainWindow/centralwidget/MultiViewWidget/CoreWidget/qt_tabwidget_stackedwidget/MultiViewWidget1/Container/Frame.2" property="visible" arguments="true" />
  <pqcompareview object="pqClientMainWindow/centralwidget/MultiViewWidget/CoreWidget/qt_tabwidget_stackedwidget/MultiViewWidget1/Container/Frame.1/CentralWidgetFrame/Viewport" baseline="$PARAVIEW_TEST_BASELINE_DIR/gui_gear_smoothed.png" threshold="5" width="480" height="320" />
  <pqcompareview object="pqClientMainWindow/centralwidget/MultiViewWidget/CoreWidget/qt_tabwidget_stackedwidget/MultiViewWidget1/Container/Frame.2/CentralWidgetFrame/Viewport" baseline="$PARAVIEW_TEST_BASELINE_DIR/gui_gear_history.png" threshold="5" width="480" height="320" />
</pqevents>
