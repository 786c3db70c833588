<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="HierarchicalCADSmoother" class="vtkHierarchicalCADSmoother"
                 label="Hierarchical CAD Smoother">
      <Documentation
        long_help="Untangles and smooths a mesh while curve and surface nodes slide on the CAD model."
        short_help="Hierarchical untangling and smoothing on the CAD model.">
        Untangles and smooths a mesh (planar triangles and quadrilaterals, or tetrahedra,
        hexahedra, wedges and pyramids; linear, or VTK Lagrange cells of orders 2 to 6 except
        pyramids) without leaving the CAD model. It minimizes the
        regularized shape distortion of the elements node by node, sweep after sweep (a
        non-linear Gauss-Seidel): nodes on CAD curves move along their curve (parameter t), nodes
        on CAD surfaces move on their surface (parameters u, v), interior nodes move freely in
        xyz. Only nodes on CAD vertices stay fixed. The input needs the point arrays
        CADEntityDimension, CADEntityTag and, optionally, CADParametricCoordinates, as written by
        the Gmsh CAD Mesh Reader; the CAD model is the STEP, IGES or BREP file of CAD File Name.
        Output 0 is the smoothed mesh with the cell arrays Quality, Distortion, Inverted and
        MinimumScaledJacobian; output 1 is the convergence history, one row per sweep.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <!-- The array selectors list only point arrays with the right number of components. -->
        <InputArrayDomain name="one_component_point_array" attribute_type="point"
                          number_of_components="1"/>
        <InputArrayDomain name="two_component_point_array" attribute_type="point"
                          number_of_components="2"/>
        <Documentation>An unstructured grid whose nodes are classified on the CAD model (open a
          .msh file with the Gmsh CAD Mesh Reader).</Documentation>
      </InputProperty>

      <StringVectorProperty name="CADFileName" label="CAD File Name" command="SetCADFileName"
                            number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Hints>
          <FileChooser extensions="step stp iges igs brep brp" file_description="CAD models"/>
        </Hints>
        <Documentation>The CAD model of the mesh: STEP (.step, .stp), IGES (.iges, .igs) or BREP
          (.brep, .brp). Leave it empty to use the CAD file given to the Gmsh CAD Mesh Reader
          upstream (the Output Messages say so). Entity tags index TopExp::MapShapes of this
          model.</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="SmoothCurves" label="Smooth Curves" command="SetSmoothCurves"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Stage 1: move the nodes on CAD curves along their curve (parameter t).
          Switch it off to keep the feature edges where the mesher put them.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SmoothSurfaces" label="Smooth Surfaces" command="SetSmoothSurfaces"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Stage 2: move the nodes on CAD surfaces on their surface (parameters u,
          v). With Smooth Curves and Smooth Surfaces off the filter is the classic fixed-boundary
          smoother.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SmoothVolume" label="Smooth Volume" command="SetSmoothVolume"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Stage 3: move the interior nodes freely in xyz (the nodes inside the face
          of a planar 2D mesh belong to this stage too).</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
                            default_values="0.01">
        <!-- A minimum only: a number entry, not a slider over twelve decades. -->
        <DoubleRangeDomain name="range" min="1e-12"/>
        <Documentation>Stop when the largest node displacement of a sweep, relative to the
          node's local element size, is below this value (1e-12 to 1; larger values are
          clamped to 1). 1e-2 is enough for untangling; 1e-4 polishes the quality.</Documentation>
      </DoubleVectorProperty>

      <!-- The last run, read back from the filter: shown greyed on the panel (the summary) or
           read from Python (all of them, e.g. smoother.GetPropertyValue("LastSweeps")). -->
      <StringVectorProperty name="LastRunSummary" label="Last Run Summary"
                            command="GetLastRunSummary" number_of_elements="1"
                            information_only="1" panel_visibility="default"
                            panel_widget="hcs_run_summary">
        <Documentation>The outcome of the last Apply: sweeps, converged or not, time, inverted
          cells before and after (untangled or not), the CAD file used.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="LastSweeps" label="Last Sweeps" command="GetLastSweeps"
                         number_of_elements="1" default_values="0" information_only="1" panel_visibility="never">
        <Documentation>Sweeps of the last run.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LastConverged" label="Last Converged" command="GetLastConverged"
                         number_of_elements="1" default_values="0" information_only="1" panel_visibility="never">
        <Documentation>1 when the last run converged (displacement below Tolerance).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LastUntangled" label="Last Untangled" command="GetLastUntangled"
                         number_of_elements="1" default_values="0" information_only="1" panel_visibility="never">
        <Documentation>1 when no smoothed cell is inverted after the last run.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="LastInvertedBefore" label="Last Inverted Before"
                            command="GetLastInvertedBefore" number_of_elements="1"
                            default_values="0" information_only="1" panel_visibility="never">
        <Documentation>Inverted smoothed cells in the input of the last run.</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="LastInvertedAfter" label="Last Inverted After"
                            command="GetLastInvertedAfter" number_of_elements="1"
                            default_values="0" information_only="1" panel_visibility="never">
        <Documentation>Inverted smoothed cells in the output of the last run.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="LastSeconds" label="Last Seconds" command="GetLastSeconds"
                            number_of_elements="1" default_values="0" information_only="1"
                            panel_visibility="never">
        <Documentation>Wall time of the sweeps of the last run, in seconds.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="LastCADFileName" label="Last CAD File Name"
                            command="GetLastCADFileName" number_of_elements="1"
                            information_only="1" panel_visibility="never">
        <Documentation>The CAD file the last run used (CAD File Name, or the input's).</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="MaximumSweeps" label="Maximum Sweeps" command="SetMaximumSweeps"
                         number_of_elements="1" default_values="100" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Upper bound on the number of hierarchical sweeps (0 to 1000000; 0 only
          measures the input).</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="ActiveSetFraction" label="Active Set Fraction"
                            command="SetActiveSetFraction" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>After the first sweep, visit a node only when a node sharing a cell with it
          moved by more than this fraction of the Tolerance (relative to its local size) since its
          last visit. The run still ends only after a full sweep that moves no node by the
          Tolerance; with the active set a full sweep skips the nodes that their last visit
          settled and whose neighbours moved by less than a quarter of the Tolerance since. 0 (the
          default) visits every node in every sweep (the paper's Algorithm 1); 1 saves 12 to 57 % of
          the visits for a quality within 0.002.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="DistortionExponent" label="Distortion Exponent"
                            command="SetDistortionExponent" number_of_elements="1"
                            default_values="2" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="2" max="64"/>
        <Documentation>The power p of the element objective, the sum over quadrature points of
          |distortion - 1|^p / p (2 to 64). 2 is the paper's objective (the sum of squares); a
          higher power weights the worst elements more: a higher minimum quality for a slightly
          lower mean.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="AutomaticDelta" label="Automatic Delta" command="SetAutomaticDelta"
                         number_of_elements="1" default_values="100" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Choose the regularization parameter delta of h(sigma) from the mesh at
          every sweep: negligible on a valid mesh, larger when elements are inverted.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="Delta" command="SetDelta" number_of_elements="1"
                            default_values="0.001" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                   property="AutomaticDelta" value="0"/>
        </Hints>
        <Documentation>The regularization parameter delta used when Automatic Delta is off. It has
          the units of det S, the ratio of an element's measure to that of the unit ideal element:
          an area in 2D, a volume in 3D (model units). Choose it small against the typical element
          measure; too small a delta gives no gradient through inverted elements.</Documentation>
      </DoubleVectorProperty>

      <!-- The array selectors: element 0 is the default array name, not the input-array index
           of SetInputArrayToProcess, because ParaView shows element 0 when the selector gets
           its default before the input has run (a filter created from Python or a state). -->
      <StringVectorProperty name="CADEntityDimension" label="CAD Entity Dimension"
                            command="SelectCADEntityDimensionArray" number_of_elements="5"
                            element_types="2 0 0 0 2" default_values_delimiter=";"
                            default_values="CADEntityDimension;0;0;0;CADEntityDimension" animateable="0"
                            panel_visibility="advanced">
        <ArrayListDomain name="array_list" input_domain_name="one_component_point_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array (one component, integer values): dimension of the CAD entity
          of each node (0 vertex, 1 curve, 2 surface, 3 volume).</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CADEntityTag" label="CAD Entity Tag"
                            command="SelectCADEntityTagArray" number_of_elements="5"
                            element_types="2 0 0 0 2" default_values_delimiter=";"
                            default_values="CADEntityTag;0;0;0;CADEntityTag" animateable="0"
                            panel_visibility="advanced">
        <ArrayListDomain name="array_list" input_domain_name="one_component_point_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array (one component, integer values): 1-based index of the node's
          entity in TopExp::MapShapes of its dimension.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CADParametricCoordinates" label="CAD Parametric Coordinates"
                            command="SelectCADParametricCoordinatesArray" number_of_elements="5"
                            element_types="2 0 0 0 2" default_values_delimiter=";"
                            default_values="CADParametricCoordinates;0;0;0;CADParametricCoordinates" animateable="0"
                            panel_visibility="advanced" panel_widget="hcs_optional_array_selector">
        <ArrayListDomain name="array_list" input_domain_name="two_component_point_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array with 2 components: (t, 0) on a curve, (u, v) on a surface.
          None, or an input without such an array: the parameters are computed by projecting
          the nodes on the CAD model (with a warning).</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="ReprojectInvalidParameters" label="Reproject Invalid Parameters"
                         command="SetReprojectInvalidParameters" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>When a node's parameters do not evaluate to its position on its CAD entity:
          off fails with a message naming the node, on recomputes them by projection.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads"
                         command="SetNumberOfThreads" number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Threads used by the smoother (0 to 1024; 0 uses every core). The result
          does not depend on it (nodes are visited colour by colour, no two nodes of a colour
          sharing a cell). Lower it when several server processes share a machine.</Documentation>
      </IntVectorProperty>

      <PropertyGroup label="CAD Model">
        <Property name="CADFileName"/>
      </PropertyGroup>
      <PropertyGroup label="Stages">
        <Property name="SmoothCurves"/>
        <Property name="SmoothSurfaces"/>
        <Property name="SmoothVolume"/>
      </PropertyGroup>
      <PropertyGroup label="Convergence">
        <Property name="Tolerance"/>
        <Property name="MaximumSweeps"/>
        <Property name="ActiveSetFraction"/>
        <Property name="DistortionExponent"/>
        <Property name="AutomaticDelta"/>
        <Property name="Delta"/>
      </PropertyGroup>
      <PropertyGroup label="Last Run">
        <Property name="LastRunSummary"/>
      </PropertyGroup>
      <PropertyGroup label="CAD Classification" panel_visibility="advanced">
        <Property name="CADEntityDimension"/>
        <Property name="CADEntityTag"/>
        <Property name="CADParametricCoordinates"/>
        <Property name="ReprojectInvalidParameters"/>
      </PropertyGroup>
      <PropertyGroup label="Performance" panel_visibility="advanced">
        <Property name="NumberOfThreads"/>
      </PropertyGroup>

      <OutputPort name="Smoothed Mesh" index="0"/>
      <OutputPort name="Convergence History" index="1"/>
      <!-- Nothing: the smoother reads no file of its own. ParaView's Information tab shows the
           file of the DefaultFileNameProperty under File Properties, by default the first
           property with a file list (CADFileName), which reads as if the CAD file were the
           data's. Internal: not a property users set or see. -->
      <StringVectorProperty name="DataFileName" number_of_elements="1" information_only="1"
                            is_internal="1"/>

      <Hints>
        <DefaultFileNameProperty name="DataFileName"/>
        <ShowInMenu category="Mesh Quality"/>
        <!-- The cells are what the filter changes: show their edges. -->
        <RepresentationType view="RenderView" type="Surface With Edges" port="0"/>
        <!-- The history is a curve per sweep: a line chart, not a spreadsheet. -->
        <View type="XYChartView" port="1"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
