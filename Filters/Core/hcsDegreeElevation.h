// Degree elevation onto the CAD model: a linear mesh becomes a mesh of complete Lagrange
// elements of order p whose new boundary nodes lie exactly on the CAD entities.
//
// Every new node belongs to one edge, face or cell of the linear mesh (its host, see
// hcsLagrangeTopology.h) and is shared by the cells around that host. Placement, host by host:
// - an edge along a CAD curve (its end nodes consecutive on the curve, hcsCurveEdgeIndex.h):
//   t interpolated at the Lagrange points between the ends' parameters (a periodic curve's
//   seam unwrapped), the node at curve(t), classified (1, curve, t);
// - a face on the domain boundary (one volume cell uses it; every cell of a 2D mesh) lies on a
//   CAD surface s (its surface corners' tag; with none, the surface nearest its centre among
//   those of the faces around its corners and, for curve corners, of the faces along their
//   curves): the (u,v) of its corners (projected when a corner is a curve or vertex node;
//   seams unwrapped against the first corner; at a pole the degenerate parameter taken from
//   the other corners), interpolated at the Lagrange points, with the face's edges on curves
//   entering through their nodes' (u,v), and the inside filled by the harmonic extension in
//   parameter space (hcsHarmonicExtension.h); nodes at s(u,v), classified (2, s, (u,v)); its
//   edges not on curves get (u,v) by linear interpolation;
// - every other node (inside the domain): the straight position plus the harmonic extension of
//   the displacement of its face's or cell's boundary nodes, classified (3, 0).
// So boundary nodes are on the CAD to round-off, and the interior follows the curved boundary
// smoothly instead of staying straight under it.
#pragma once

#include "hcsGeometryModel.h"
#include "hcsSmoothingMesh.h"

#include <string>
#include <vector>

namespace hcs
{

struct DegreeElevationOptions
{
  /// Target order, 2..MaximumLagrangeOrder.
  int Order = 2;
  /// Distances below RelativeTolerance * ModelSize count as "on the entity" (a CAD vertex at a
  /// curve end, a corner node on a candidate surface).
  double RelativeTolerance = 1e-6;
};

struct DegreeElevationResult
{
  /// Empty on success, otherwise why the mesh could not be elevated (Mesh is then empty).
  std::string Message;
  /// The elevated mesh: the input's nodes first with their indices, the new nodes after them;
  /// cells in the input's order, each the Lagrange cell of its family (VTK node order).
  SmoothingMesh Mesh;
  /// How every node of Mesh interpolates the input's nodes (for point data): node n is
  /// sum_k SourceWeights[k] * (input node SourceNodes[k]) for k in
  /// [SourceOffsets[n], SourceOffsets[n + 1]): the linear shape functions of its host.
  std::vector<long long> SourceOffsets;
  std::vector<long long> SourceNodes;
  std::vector<double> SourceWeights;
  /// New nodes by where they were placed.
  long long NewCurveNodes = 0;
  long long NewSurfaceNodes = 0;
  long long NewInteriorNodes = 0;
};

/// Elevates every cell of `mesh` (linear triangles, quadrilaterals, tetrahedra, hexahedra,
/// wedges; 2D cells of a volume mesh are elevated with the volume cells' face nodes) to
/// options.Order. mesh must pass ValidateSmoothingMesh apart from the dimension check (2D
/// cells may come with a volume mesh; Dimension is the highest cell dimension) and have linear
/// cells only; pyramids have no Lagrange counterpart and are refused.
DegreeElevationResult ElevateDegree(const SmoothingMesh& mesh,
  const GeometryModel& geometry,
  const DegreeElevationOptions& options = DegreeElevationOptions());

} // namespace hcs
