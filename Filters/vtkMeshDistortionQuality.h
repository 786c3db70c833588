/**
 * @class   vtkMeshDistortionQuality
 * @brief   Per-cell shape quality of a mesh from the regularized distortion of the paper.
 *
 * Adds to the cells of any vtkUnstructuredGrid (input kept, shallow-copied):
 *  - `Quality` (double): q = 1 / eta_e in [0, 1], 1 for the ideal element, 0 when inverted; the
 *    active scalars (ParaView colours the output by it, as after its own Mesh Quality),
 *  - `Distortion` (double): eta_e, the L2 norm of the point-wise distortion over the ideal
 *    element (Eq. 4); +inf when inverted and Delta = 0, the regularized value when Delta > 0,
 *  - `Inverted` (unsigned char): 1 when the Jacobian determinant is not positive at a corner or
 *    quadrature point (Lagrange cells: at a quadrature point or node),
 *  - `MinimumScaledJacobian` (double): the smallest corner scaled Jacobian (Lagrange cells: the
 *    smallest scaled Jacobian at the nodes).
 * Linear triangles, quadrilaterals, tetrahedra, hexahedra, wedges and pyramids are supported,
 * and Lagrange triangles, quadrilaterals, tetrahedra, hexahedra and wedges of orders 2 to 6
 * (VTK_LAGRANGE_*: the curved element is measured against the straight-sided ideal of its
 * family, with a quadrature exact for its Jacobian determinant); other cells get NaN
 * (Inverted 0) and one warning naming their types. 2D cells are measured in the plane of the 2D
 * part of the mesh.
 *
 * Field data: one array per cell type present plus `AllCells`, named `<Type>QualityStatistics`
 * (for example `TetrahedronQualityStatistics`), 7 components Count, Inverted, Minimum, Maximum,
 * Mean, StandardDeviation, MinimumScaledJacobian: the rows of the paper's Table 1. Output port 1
 * holds the same statistics as a vtkTable (one row per type, then `All`).
 *
 * The smoother (vtkHierarchicalCADSmoother) computes its output arrays with this filter.
 *
 * Ghost cells (vtkGhostType DUPLICATECELL) get their arrays but stay out of the statistics. In a
 * distributed pipeline (Controller with more than one process) the statistics and the plane of
 * a 2D mesh are those of all ranks' cells together (exact sums: the serial run's numbers), the
 * same field data on every rank, and the table's rows on rank 0 only (ParaView appends the
 * ranks' tables).
 */
#pragma once

#include "hcsFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

class vtkMultiProcessController;

class HCSFILTERS_EXPORT vtkMeshDistortionQuality : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkMeshDistortionQuality* New();
  vtkTypeMacro(vtkMeshDistortionQuality, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Regularization delta of h(sigma), in units of det S. 0 (default): the plain distortion,
  /// infinite for inverted cells. > 0: the regularized distortion the smoother minimizes.
  vtkSetClampMacro(Delta, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Delta, double);
  ///@}

  ///@{
  /// Which cells are measured: 0 (default) every supported cell; 2 or 3 only the cells of that
  /// dimension (the others get NaN, no warning, and stay out of the statistics). The smoother
  /// sets it to the dimension it smooths, so that boundary faces carried along with a volume
  /// mesh do not enter the Table-1 statistics.
  vtkSetClampMacro(CellDimension, int, 0, 3);
  vtkGetMacro(CellDimension, int);
  ///@}

  ///@{
  /// The ranks whose cells the statistics cover: by default the global controller. With more
  /// than one process every rank must run the filter at the same time; null: this piece only.
  virtual void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkMeshDistortionQuality();
  ~vtkMeshDistortionQuality() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Delta = 0.0;
  int CellDimension = 0;
  vtkMultiProcessController* Controller = nullptr;

private:
  vtkMeshDistortionQuality(const vtkMeshDistortionQuality&) = delete;
  void operator=(const vtkMeshDistortionQuality&) = delete;
};
