/**
 * @class   vtkGmshCADMeshReader
 * @brief   Reads a Gmsh mesh (.msh) with the CAD classification of its nodes.
 *
 * The file is read with the Gmsh API (gmsh stays the parser), MSH 4.1 or 2.2, ASCII or binary.
 * libgmsh 4.8 crashes on some malformed files, so it only sees a file that passed a structural
 * pre-scan (hcsMshPreScan.h: counts, tag ranges, node and entity references, sizes against the
 * file length); a refusal names the section and the line (or byte offset).
 *
 * Every node is stored by gmsh on its lowest-dimensional model entity; the output
 * vtkUnstructuredGrid carries that classification as point data:
 *  - `CADEntityDimension` (int: 0 vertex, 1 curve, 2 surface, 3 volume interior),
 *  - `CADEntityTag` (int: gmsh's entity tag, which for a mesh of a STEP file read by gmsh is the
 *    1-based index of the entity in TopExp::MapShapes),
 *  - `CADParametricCoordinates` (double, 2 components: (t,0) on a curve, (u,v) on a surface,
 *    (0,0) otherwise; taken from the file, so it should be written with Mesh.SaveParametric=1),
 *  - `GmshNodeTag` (vtkIdType: the node's tag in the file).
 * Cell data: `GmshElementType` (int, gmsh's element type number), `GmshElementTag` (vtkIdType)
 * and `GmshEntityTag` (int: the entity the element is classified on).
 *
 * Only elements of one dimension are output: by default the highest one present (a volume mesh
 * gives its volume elements, a surface mesh its surface elements), or ElementDimension if set.
 * Only the nodes those elements use become points. Linear elements become VTK_TRIANGLE, QUAD,
 * TETRA, HEXAHEDRON, WEDGE or PYRAMID; complete high-order ones become VTK Lagrange cells
 * (triangle, quadrilateral, tetrahedron, hexahedron, wedge). The gmsh-to-VTK node permutation is
 * derived, per gmsh element type, by matching gmsh's reference node coordinates with the VTK
 * cell's parametric coordinates, and cached. Incomplete (serendipity) elements and high-order
 * pyramids are rejected with an error.
 *
 * When CADFileName is set (STEP, IGES or BREP), the classification is validated against that
 * model (hcs::ValidateNodeClassification: tags in range, vertex nodes on their vertex, parameters
 * evaluating to the node position within CADRelativeTolerance * model size); a failed validation
 * fails the request with the report. Curve/surface nodes without stored parameters get them by
 * projection on the CAD model (with a warning); without a CAD model they stay (0,0) with a
 * warning. The CAD file name is passed downstream as the field data string array `CADFileName`
 * (vtkHierarchicalCADSmoother uses it when its own CADFileName is empty).
 *
 * Pieces (hcsReaderPieces.cxx): asked for piece p of n > 1, the reader gives the cells of
 * piece p of a recursive coordinate bisection of the cell centroids (hcsRecursiveBisection.h)
 * and the nodes they use, with point data `GlobalPointIds` and cell data `GlobalCellIds`, the
 * point and cell numbers of the whole mesh (set as the global ids). In a distributed pipeline
 * (pvbatch / pvserver under MPI, one piece per rank of Controller) rank 0 reads the file and
 * sends every rank its piece; a process asking for one piece on its own reads the file and
 * keeps that piece.
 *
 * Errors (missing file, a FIFO, directory or device, a file that does not start with $MeshFormat
 * or does not end in .msh, a refusal of the pre-scan, a file gmsh cannot read as a mesh, no
 * elements, unsupported element types, CAD problems) are reported with vtkErrorMacro and fail the
 * request with an empty output; they never abort or block the process.
 *
 * Gmsh is a process-wide singleton: it is initialized once, reads are serialized, and each read
 * starts from a cleared gmsh state.
 */
#pragma once

#include "hcsFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

class vtkMultiProcessController;
class vtkPoints;

class HCSFILTERS_EXPORT vtkGmshCADMeshReader : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkGmshCADMeshReader* New();
  vtkTypeMacro(vtkGmshCADMeshReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The Gmsh mesh file (.msh, MSH 4.1 or 2.2, ASCII or binary). Required.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Optional CAD model of the mesh (.step/.stp, .iges/.igs, .brep/.brp): when set, the node
  /// classification is validated against it.
  vtkSetStringMacro(CADFileName);
  vtkGetStringMacro(CADFileName);
  ///@}

  ///@{
  /// Dimension of the elements to output: -1 (default) the highest dimension present, else 1..3.
  vtkSetClampMacro(ElementDimension, int, -1, 3);
  vtkGetMacro(ElementDimension, int);
  ///@}

  ///@{
  /// Relative tolerance (times the CAD model size) of the classification check. Default 1e-6.
  vtkSetClampMacro(CADRelativeTolerance, double, 0.0, 1.0);
  vtkGetMacro(CADRelativeTolerance, double);
  ///@}

  /// True when `path` is a regular file whose first line starts with "$MeshFormat" (what gmsh
  /// itself tests). Opens nothing but a regular file, so that ParaView's file dialog cannot block
  /// on a FIFO; cheap to call.
  static bool CanReadFile(const char* path);

  ///@{
  /// The ranks that read the pieces together (default: the global controller): rank 0 reads
  /// and sends the others their pieces. Null: every process reads the file for its piece.
  virtual void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkGmshCADMeshReader();
  ~vtkGmshCADMeshReader() override;

  /// Declares that the reader splits the mesh into pieces.
  int RequestInformation(vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  /// The requested piece (hcsReaderPieces.cxx); the whole mesh when one piece is asked for.
  int RequestData(vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  /// Reads the whole file into the output.
  int ReadWholeMesh(vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector);

  char* FileName = nullptr;
  char* CADFileName = nullptr;
  int ElementDimension = -1;
  double CADRelativeTolerance = 1e-6;
  vtkMultiProcessController* Controller = nullptr;

private:
  /// FileName names a regular file that starts with $MeshFormat, ends in .msh and passes the
  /// structural pre-scan (hcsMshPreScan.h): only then may gmsh read it.
  bool CheckFile();
  /// Against CADFileName, when set (parameters computed by projection where missing).
  bool ValidateClassification(vtkPoints* points,
    int* dimension,
    int* entityTag,
    double* parameters,
    long long missingParameters);

  vtkGmshCADMeshReader(const vtkGmshCADMeshReader&) = delete;
  void operator=(const vtkGmshCADMeshReader&) = delete;
};
