<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="MeshDistortionQuality" class="vtkMeshDistortionQuality"
                 label="Mesh Distortion Quality">
      <Documentation
        long_help="Per-cell shape quality 1/eta from the algebraic shape distortion, with Table-1 statistics."
        short_help="Shape quality of every cell from the distortion measure.">
        Measures every linear triangle, quadrilateral, tetrahedron, hexahedron, wedge and pyramid
        against the regular element of its type. Adds the cell arrays Quality (1/eta in [0, 1],
        1 for the regular element, 0 for an inverted cell), Distortion (eta, infinite for an
        inverted cell unless Delta is positive), Inverted (1 when the Jacobian determinant is not
        positive at a corner or quadrature point) and MinimumScaledJacobian. Other cell types get
        NaN. The second output is a table with one row per cell type and a final row All: count,
        inverted count, minimum, maximum, mean and standard deviation of the quality and the
        minimum scaled Jacobian. The same statistics are stored in the field data of the mesh.
        2D cells are measured in the plane of the surface mesh; on a curved surface each cell is
        measured in its own plane and inverted 2D cells cannot be detected.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>The mesh to measure. It is not modified.</Documentation>
      </InputProperty>

      <DoubleVectorProperty name="Delta" command="SetDelta" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Regularization parameter of h(sigma), in units of the Jacobian
          determinant det S (length^n for an n-dimensional cell). 0: the plain distortion,
          infinite for inverted cells. Positive: the regularized distortion that the smoother
          minimizes, finite for inverted cells, which ranks them by how badly they are inverted.
          Quality stays 0 for inverted cells either way.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="CellDimension" label="Cell Dimension" command="SetCellDimension"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="All cells"/>
          <Entry value="2" text="2D cells only"/>
          <Entry value="3" text="3D cells only"/>
        </EnumerationDomain>
        <Documentation>Which cells are measured. With 2D or 3D only, the other cells get NaN and
          stay out of the statistics (for example the boundary faces exported with a volume
          mesh).</Documentation>
      </IntVectorProperty>

      <OutputPort name="Mesh" index="0"/>
      <OutputPort name="Statistics" index="1"/>
      <Hints>
        <ShowInMenu category="Mesh Quality"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
