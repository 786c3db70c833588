// Quality of a whole mesh given as flat arrays (the layout the VTK filters and the smoother
// share): per-cell distortion, quality, inverted flag and minimum scaled Jacobian, and the
// statistics of the paper's Table 1 per element type and overall.
#pragma once

#include "hcsDistortion.h"
#include "hcsElementType.h"
#include "hcsPlanarFrame.h"

#include <array>
#include <vector>

namespace hcs
{

/// A mesh as flat arrays. Cell c has type Types[c] and nodes
/// Connectivity[Offsets[c] .. Offsets[c + 1]) (Offsets has NumberOfCells + 1 entries) in VTK
/// order; Points holds 3 doubles per point. The number of nodes gives the cell's order
/// (CellOrder: linear cells, or complete Lagrange cells of order 2..MaximumLagrangeOrder).
/// 2D cells are evaluated in Frame (see hcsPlanarFrame.h); Frame is ignored for 3D cells.
struct MeshView
{
  const ElementType* Types = nullptr;
  const long long* Offsets = nullptr;
  const long long* Connectivity = nullptr;
  long long NumberOfCells = 0;
  const double* Points = nullptr;
  long long NumberOfPoints = 0;
  PlanarFrame Frame;
  /// When true, every 2D cell is evaluated in its own frame (normal = its Newell vector area)
  /// instead of Frame. Only for non-planar surface meshes: such a frame always makes the cell
  /// look valid, so inverted 2D cells are NOT detected then.
  bool PerCellPlanarFrames = false;
};

/// Statistics of the element quality over a set of cells (a row of the paper's Table 1).
/// Inverted cells count with quality 0 (they are included in Minimum, Mean, StandardDeviation).
struct QualityStatistics
{
  long long Count = 0;
  long long Inverted = 0;
  double Minimum = 0.0;
  double Maximum = 0.0;
  double Mean = 0.0;
  /// Population standard deviation (divides by Count).
  double StandardDeviation = 0.0;
  /// Minimum of the per-cell minimum scaled Jacobians.
  double MinimumScaledJacobian = 0.0;
};

struct MeshQuality
{
  std::vector<double> Distortion;            // per cell, +inf when inverted
  std::vector<double> Quality;               // per cell, 0 when inverted
  std::vector<unsigned char> Inverted;       // per cell, 1 when inverted
  std::vector<double> MinimumScaledJacobian; // per cell
  std::vector<double> MinimumDeterminant;    // per cell, units of det S (see hcsDistortion.h)
  /// Indexed by static_cast<int>(ElementType); Count = 0 for absent types.
  std::array<QualityStatistics, NumberOfElementTypes> PerType;
  QualityStatistics Overall;
};

/// Evaluates every cell: EvaluateElementQuality() (delta = 0). With delta > 0 (units of det S)
/// Distortion is the regularised ElementDistortion() instead, finite for inverted cells, and
/// Quality = 1 / Distortion for valid cells; inverted cells keep Quality = 0 either way.
MeshQuality EvaluateMeshQuality(const MeshView& mesh, double delta = 0.0);

/// Statistics of a list of per-cell qualities / scaled Jacobians / inverted flags.
QualityStatistics ComputeQualityStatistics(const double* quality,
  const double* scaledJacobian,
  const unsigned char* inverted,
  long long count);

/// The mesh-level frame for the 2D cells of `mesh` (Frame member ignored): normal = normalised
/// sum of the 2D cells' vector areas, origin = centroid of their nodes. Returns false (and the
/// default XY frame) when there is no 2D cell or the summed area vanishes.
bool ComputeMeshPlanarFrame(const MeshView& mesh, PlanarFrame& frame);

/// Largest distance from the plane of `frame` of the nodes of the 2D cells of `mesh` (0 if none):
/// callers compare it with the mesh size to decide whether one frame is meaningful.
double MaximumPlaneDistance(const MeshView& mesh, const PlanarFrame& frame);

/// Gathers the coordinates of cell c into X (ElementDimension doubles per node, projected into
/// mesh.Frame, or the cell's own frame, for 2D cells). X must hold 3 doubles per node of the
/// cell (2D cells use the first 2 per node).
void GatherCellCoordinates(const MeshView& mesh, long long c, double* X);

/// The reference element of cell c (its family and the order its node count gives). The cell
/// must have a valid node count (see CellOrder).
const ReferenceElement& CellReferenceElement(const MeshView& mesh, long long c);

} // namespace hcs
