/**
 * @class   vtkCADDegreeElevation
 * @brief   Raises a linear mesh to Lagrange cells of order p with the new boundary nodes on the
 *          CAD model.
 *
 * The input is a vtkUnstructuredGrid of linear cells classified on a CAD model (STEP, IGES or
 * BREP in CADFileName) by the point arrays `CADEntityDimension`, `CADEntityTag` and
 * `CADParametricCoordinates` (input arrays 0, 1, 2, as for vtkHierarchicalCADSmoother). Every
 * triangle, quadrilateral, tetrahedron, hexahedron and wedge becomes the VTK Lagrange cell of
 * its family and of order Order (2 to 6), sharing the new nodes of its edges and faces with its
 * neighbours. New nodes inside an edge that lies along a CAD curve are placed at parameters
 * interpolated between the edge's ends, on the curve; new nodes of a boundary face are placed
 * at parameters interpolated over the face's corners, on its CAD surface (seams and poles
 * handled); interior nodes follow the curved boundary (harmonic extension of its
 * displacement). See Documentation/theory-high-order.md.
 *
 * Output: the Lagrange mesh (the input's points first, in the same order, then the new ones;
 * cells in the input's order, vertices and lines copied unchanged), double-precision points,
 * the classification arrays extended to the new nodes (curve nodes (1, curve, (t, 0)), surface
 * nodes (2, face, (u, v)), interior nodes (3, 0)), every other point array interpolated at the
 * new nodes with the linear shape functions, cell and field data passed. The input is never
 * modified. Smooth the result with vtkHierarchicalCADSmoother (it takes Lagrange cells): the
 * paper's pipeline is linear smoothing, elevation, high-order smoothing.
 *
 * Errors: no CAD file, a classification that does not match the model (see
 * ReprojectInvalidParameters), cells that are already of high order, pyramids (no Lagrange
 * pyramid exists), unsupported cells.
 */
#pragma once

#include "hcsFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

class vtkDataArray;

class HCSFILTERS_EXPORT vtkCADDegreeElevation : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkCADDegreeElevation* New();
  vtkTypeMacro(vtkCADDegreeElevation, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The CAD model (STEP .step/.stp, IGES .iges/.igs or BREP .brep/.brp). Required.
  vtkSetStringMacro(CADFileName);
  vtkGetStringMacro(CADFileName);
  ///@}

  ///@{
  /// Polynomial order of the output cells, 2 to 6. Default 2.
  vtkSetClampMacro(Order, int, 2, 6);
  vtkGetMacro(Order, int);
  ///@}

  ///@{
  /// What to do when a node's parameters do not evaluate to its position on its CAD entity:
  /// off (default) fails the request naming the node; on recomputes them by projection.
  vtkSetMacro(ReprojectInvalidParameters, bool);
  vtkGetMacro(ReprojectInvalidParameters, bool);
  vtkBooleanMacro(ReprojectInvalidParameters, bool);
  ///@}

protected:
  vtkCADDegreeElevation();
  ~vtkCADDegreeElevation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Input array `index`, or the point array `conventionalName` when the selection names no
  /// array of the input (a ParaView proxy created before its input ran).
  vtkDataArray* ClassificationArray(int index,
    const char* conventionalName,
    vtkInformationVector** inputVector);

  char* CADFileName = nullptr;
  int Order = 2;
  bool ReprojectInvalidParameters = false;

private:
  vtkCADDegreeElevation(const vtkCADDegreeElevation&) = delete;
  void operator=(const vtkCADDegreeElevation&) = delete;
};
