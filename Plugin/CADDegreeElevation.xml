<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="CADDegreeElevation" class="vtkCADDegreeElevation"
                 label="CAD Degree Elevation">
      <Documentation
        long_help="Raises a linear mesh to Lagrange cells of order p with the new boundary nodes on the CAD model."
        short_help="Degree elevation onto the CAD model.">
        Turns every linear triangle, quadrilateral, tetrahedron, hexahedron and wedge into the VTK
        Lagrange cell of its family of order Order (2 to 6). New nodes inside a mesh edge along a
        CAD curve are placed at parameters interpolated between the edge's end parameters and
        evaluated on the curve; new nodes of a boundary face at parameters interpolated over the
        face and evaluated on its CAD surface (seams, poles and periodic parameters handled), so
        they lie exactly on the model. Interior nodes follow the curved boundary (a harmonic
        extension of its displacement). The output keeps the input's points first, extends
        CADEntityDimension, CADEntityTag and CADParametricCoordinates to the new nodes and
        interpolates the other point arrays. Smooth the result with the Hierarchical CAD
        Smoother: linear smoothing, then elevation, then high-order smoothing is the paper's
        pipeline (Table 2). Pyramids and cells that are already of high order are rejected.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <InputArrayDomain name="one_component_point_array" attribute_type="point"
                          number_of_components="1"/>
        <InputArrayDomain name="two_component_point_array" attribute_type="point"
                          number_of_components="2"/>
        <Documentation>A linear unstructured grid whose nodes are classified on the CAD model
          (open a .msh file with the Gmsh CAD Mesh Reader). It is not modified.</Documentation>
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

      <IntVectorProperty name="Order" label="Order" command="SetOrder" number_of_elements="1"
                         default_values="2">
        <IntRangeDomain name="range" min="2" max="6"/>
        <Documentation>Polynomial order of the output cells, 2 to 6.</Documentation>
      </IntVectorProperty>

      <StringVectorProperty name="CADEntityDimension" label="CAD Entity Dimension"
                            command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="0 0 0 0 2" default_values_delimiter=";"
                            default_values="0;0;0;0;CADEntityDimension" animateable="0"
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
                            command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="0 0 0 0 2" default_values_delimiter=";"
                            default_values="1;0;0;0;CADEntityTag" animateable="0"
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
                            command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="0 0 0 0 2" default_values_delimiter=";"
                            default_values="2;0;0;0;CADParametricCoordinates" animateable="0"
                            panel_visibility="advanced">
        <ArrayListDomain name="array_list" input_domain_name="two_component_point_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Point array with 2 components: (t, 0) on a curve, (u, v) on a
          surface.</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="ReprojectInvalidParameters" label="Reproject Invalid Parameters"
                         command="SetReprojectInvalidParameters" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>When a node's parameters do not evaluate to its position on its CAD entity:
          off fails the request naming the node; on recomputes them by projection.</Documentation>
      </IntVectorProperty>

      <PropertyGroup label="CAD Model">
        <Property name="CADFileName"/>
        <Property name="Order"/>
      </PropertyGroup>
      <PropertyGroup label="CAD Classification" panel_visibility="advanced">
        <Property name="CADEntityDimension"/>
        <Property name="CADEntityTag"/>
        <Property name="CADParametricCoordinates"/>
        <Property name="ReprojectInvalidParameters"/>
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Mesh Quality"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
