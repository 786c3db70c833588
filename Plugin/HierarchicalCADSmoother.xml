<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="HierarchicalCADSmoother" class="vtkHierarchicalCADSmoother"
                 label="Hierarchical CAD Smoother">
      <Documentation
        long_help="Untangles and smooths a mesh while curve and surface nodes slide on the CAD model."
        short_help="Hierarchical untangling and smoothing on the CAD model.">
        Minimizes the regularized shape distortion of the elements node by node with a hierarchical
        non-linear Gauss-Seidel: curve nodes move along their CAD curve (parameter t), then surface
        nodes on their CAD surface (parameters u,v), then interior nodes in xyz. Only nodes on CAD
        vertices are fixed. The point arrays CADEntityDimension, CADEntityTag and
        CADParametricCoordinates classify every node on the CAD model given by CAD File Name
        (STEP, IGES or BREP). The output has per-cell Quality, Distortion and Inverted arrays; the
        second output is a table with the convergence history, one row per sweep.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point"/>
        <Documentation>An unstructured grid whose nodes are classified on the CAD model.</Documentation>
      </InputProperty>

      <StringVectorProperty name="CADFileName" label="CAD File Name" command="SetCADFileName"
                            number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Hints>
          <FileChooser extensions="step stp iges igs brep brp" file_description="CAD models"/>
        </Hints>
        <Documentation>The CAD model of the mesh: STEP (.step, .stp), IGES (.iges, .igs) or BREP
          (.brep, .brp). Entity tags index TopExp::MapShapes of this model.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CADEntityDimension" label="CAD Entity Dimension"
                            command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="0 0 0 0 2" default_values_delimiter=";"
                            default_values="0;0;0;0;CADEntityDimension" animateable="0">
        <ArrayListDomain name="array_list" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array: dimension of the CAD entity of each node (0 vertex, 1 curve,
          2 surface, 3 volume).</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CADEntityTag" label="CAD Entity Tag"
                            command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="0 0 0 0 2" default_values_delimiter=";"
                            default_values="1;0;0;0;CADEntityTag" animateable="0">
        <ArrayListDomain name="array_list" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array: 1-based index of the node's entity in TopExp::MapShapes of its
          dimension.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CADParametricCoordinates" label="CAD Parametric Coordinates"
                            command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="0 0 0 0 2" default_values_delimiter=";"
                            default_values="2;0;0;0;CADParametricCoordinates" animateable="0">
        <ArrayListDomain name="array_list" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array with 2 components: (t, 0) on a curve, (u, v) on a surface. When
          the input has no such array the parameters are computed by projection (with a
          warning).</Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1"
                            default_values="0.01">
        <DoubleRangeDomain name="range" min="1e-12" max="1"/>
        <Documentation>Sweeps stop when the largest node displacement of a sweep, relative to the
          node's local element size, is below this value.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="MaximumSweeps" label="Maximum Sweeps" command="SetMaximumSweeps"
                         number_of_elements="1" default_values="100">
        <IntRangeDomain name="range" min="0" max="10000"/>
        <Documentation>Upper bound on the number of hierarchical sweeps.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="AutomaticDelta" label="Automatic Delta" command="SetAutomaticDelta"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Choose the regularization parameter delta of h(sigma) from the mesh at
          every sweep: negligible on a valid mesh, larger when elements are inverted.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="Delta" command="SetDelta" number_of_elements="1"
                            default_values="0.001">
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

      <IntVectorProperty name="SmoothCurves" label="Smooth Curve Nodes" command="SetSmoothCurves"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Move nodes along their CAD curves (parameter t).</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SmoothSurfaces" label="Smooth Surface Nodes"
                         command="SetSmoothSurfaces" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Move nodes on their CAD surfaces (parameters u, v). With curves and surfaces
          off this is the classic fixed-boundary smoother.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SmoothVolume" label="Smooth Interior Nodes" command="SetSmoothVolume"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Move interior nodes in xyz.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="ReprojectInvalidParameters" label="Reproject Invalid Parameters"
                         command="SetReprojectInvalidParameters" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>When a node's parameters do not evaluate to its position on its CAD entity:
          off fails with a message naming the node, on recomputes them by projection.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads"
                         command="SetNumberOfThreads" number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1024"/>
        <Documentation>Threads used by the smoother; 0 uses every core. The result does not depend
          on it (nodes are visited colour by colour, no two nodes of a colour sharing a cell).
          Lower it when several server processes share a machine.</Documentation>
      </IntVectorProperty>

      <PropertyGroup label="CAD Classification">
        <Property name="CADFileName"/>
        <Property name="CADEntityDimension"/>
        <Property name="CADEntityTag"/>
        <Property name="CADParametricCoordinates"/>
        <Property name="ReprojectInvalidParameters"/>
      </PropertyGroup>
      <PropertyGroup label="Optimization">
        <Property name="Tolerance"/>
        <Property name="MaximumSweeps"/>
        <Property name="AutomaticDelta"/>
        <Property name="Delta"/>
        <Property name="SmoothCurves"/>
        <Property name="SmoothSurfaces"/>
        <Property name="SmoothVolume"/>
      </PropertyGroup>

      <OutputPort name="Smoothed Mesh" index="0"/>
      <OutputPort name="Convergence History" index="1"/>
      <Hints>
        <ShowInMenu category="Mesh Quality"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
