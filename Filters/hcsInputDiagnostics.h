// Checks of a mesh's geometry before smoothing that catch what would otherwise give silently
// wrong results: non-finite or absurdly far coordinates (a corrupt file, or a mesh in other
// units than its CAD model), coincident nodes (a mesh that was never merged: its cells are not
// connected there) and zero-volume cells (every corner flat: no smoother can give them a shape).
// Only the nodes and cells the smoother uses are looked at.
#pragma once

#include "hcsSmoothingMesh.h"

namespace hcs
{

/// The first node of a cell with a NaN or infinite coordinate, or -1.
long long FirstNonFiniteNode(const SmoothingMesh& mesh);

/// The node of a cell farthest outside the box [minimum, maximum], if farther than `reach`
/// (else -1); `distance` receives its distance to the box.
long long FarthestNodeOutside(const SmoothingMesh& mesh,
  const double minimum[3],
  const double maximum[3],
  double reach,
  double& distance);

struct CoincidentNodes
{
  long long Count = 0; ///< nodes that coincide with an earlier one
  long long First = -1, Second = -1;
};

/// Nodes of cells closer than `tolerance` to another node of a cell (in every coordinate).
CoincidentNodes FindCoincidentNodes(const SmoothingMesh& mesh, double tolerance);

struct DegenerateCells
{
  long long Count = 0;
  long long First = -1;
};

/// Cells whose every corner is flat: the corner's edge vectors span (almost) no area or volume,
/// |det| <= 1e-10 x the product of their lengths. Such a cell has zero measure.
DegenerateCells FindDegenerateCells(const SmoothingMesh& mesh);

} // namespace hcs
