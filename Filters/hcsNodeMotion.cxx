#include "hcsNodeMotion.h"

#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"

namespace hcs
{
SmoothingStage StageOfNode(int dimension, int meshDimension)
{
  switch (dimension)
  {
    case 1:
      return SmoothingStage::Curves;
    case 2:
      // A planar 2D mesh is smoothed in its plane: the face's nodes are its interior.
      return meshDimension == 3 ? SmoothingStage::Surfaces : SmoothingStage::Volume;
    case 3:
      return SmoothingStage::Volume;
    default:
      return SmoothingStage::None;
  }
}

void AddNodeMotionArrays(vtkPoints* input,
  vtkPoints* smoothed,
  const std::vector<int>& dimension,
  int meshDimension,
  vtkPointData* out)
{
  const auto n = static_cast<vtkIdType>(dimension.size()); // input may be null when empty
  vtkNew<vtkDoubleArray> displacement;
  displacement->SetName("Displacement");
  displacement->SetNumberOfComponents(3);
  displacement->SetNumberOfTuples(n);
  vtkNew<vtkIntArray> stage;
  stage->SetName("SmoothingStage");
  stage->SetNumberOfTuples(n);
  for (vtkIdType p = 0; p < n; ++p)
  {
    double before[3];
    double after[3];
    input->GetPoint(p, before);
    smoothed->GetPoint(p, after);
    const double d[3] = { after[0] - before[0], after[1] - before[1], after[2] - before[2] };
    displacement->SetTypedTuple(p, d);
    // An unmoved node keeps its coordinates bit for bit (float inputs convert exactly).
    const bool moved = d[0] != 0.0 || d[1] != 0.0 || d[2] != 0.0;
    const int entity = dimension[static_cast<std::size_t>(p)];
    stage->SetValue(p, moved ? static_cast<int>(StageOfNode(entity, meshDimension)) : 0);
  }
  out->AddArray(stage);
  out->SetVectors(displacement);
}
} // namespace hcs
