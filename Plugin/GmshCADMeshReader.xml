<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="GmshCADMeshReader" class="vtkGmshCADMeshReader"
                 label="Gmsh CAD Mesh Reader">
      <Documentation
        long_help="Reads a Gmsh mesh (.msh) with the CAD classification of its nodes."
        short_help="Gmsh mesh with CAD node classification.">
        Reads a Gmsh mesh file with the Gmsh library and outputs the elements of the highest
        dimension (or of Element Dimension) as an unstructured grid; high-order elements become
        VTK Lagrange cells. Point arrays: CADEntityDimension, CADEntityTag,
        CADParametricCoordinates (from the file; write it with Mesh.SaveParametric = 1) and
        GmshNodeTag; cell arrays: GmshElementType, GmshElementTag, GmshEntityTag. When a CAD file
        is given, the node classification is checked against it and the read fails with a report
        if it does not match.
      </Documentation>

      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The Gmsh mesh file (.msh).</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CADFileName" label="CAD File Name" command="SetCADFileName"
                            number_of_elements="1" animateable="0" default_values="">
        <FileListDomain name="files"/>
        <Hints>
          <FileChooser extensions="step stp iges igs brep brp" file_description="CAD models"/>
        </Hints>
        <Documentation>Optional CAD model (STEP, IGES or BREP) to validate the node
          classification against. Entity tags index TopExp::MapShapes of this model.</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="ElementDimension" label="Element Dimension"
                         command="SetElementDimension" number_of_elements="1"
                         default_values="-1">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="Highest present"/>
          <Entry value="1" text="Curves (1D)"/>
          <Entry value="2" text="Surfaces (2D)"/>
          <Entry value="3" text="Volumes (3D)"/>
        </EnumerationDomain>
        <Documentation>Which elements to output.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="CADRelativeTolerance" label="CAD Relative Tolerance"
                            command="SetCADRelativeTolerance" number_of_elements="1"
                            default_values="1e-6" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Tolerance of the CAD check, relative to the model size.</Documentation>
      </DoubleVectorProperty>

      <Hints>
        <ReaderFactory extensions="msh" file_description="Gmsh mesh with CAD classification"/>
        <!-- CADFileName also has a file list domain: name the one the file dialog sets. -->
        <DefaultFileNameProperty name="FileName"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
