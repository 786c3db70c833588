// Where the smoother moved the nodes: the point arrays that let a user see it (glyphs of the
// displacement, a warp, colouring by stage).
#pragma once

#include "vtkType.h"

#include <vector>

class vtkPointData;
class vtkPoints;

namespace hcs
{
/// The stages of the hierarchical sweep, as SmoothingStage values (0: the node did not move).
enum class SmoothingStage : int
{
  None = 0,
  Curves = 1,
  Surfaces = 2,
  Volume = 3
};

/// The stage that moves a node of CAD dimension `dimension` in a mesh of cell dimension
/// `meshDimension`: curve nodes in stage 1, surface nodes in stage 2, interior nodes in stage 3;
/// in a planar 2D mesh the face's nodes are the interior (stage 3). Vertex nodes: None.
SmoothingStage StageOfNode(int dimension, int meshDimension);

/// Adds to `out` the point arrays `Displacement` (3 components, smoothed minus input position;
/// made the active vectors, so that Warp By Vector and Glyph pick it) and `SmoothingStage`
/// (int: the stage that moved the node, 0 for a node that did not move).
/// `smoothed` holds the output points (the input's, moved), `dimension` their CAD entity
/// dimension, `meshDimension` the smoothed cells' dimension.
void AddNodeMotionArrays(vtkPoints* input,
  vtkPoints* smoothed,
  const std::vector<int>& dimension,
  int meshDimension,
  vtkPointData* out);
} // namespace hcs
