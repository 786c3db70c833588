// The high-order pipeline through the VTK classes, as ParaView and hcsmooth run it: a linear mesh
// read with its CAD classification, raised by vtkCADDegreeElevation, smoothed by
// vtkHierarchicalCADSmoother. The core has its own tests; these catch what only the VTK layer
// does with cells of many nodes (the canonical cell order, the arrays in and out).

#include "hcsHighOrderTestUtilities.h"

#include <gtest/gtest.h>

#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>

#include <cmath>
#include <string>

namespace
{
using namespace hcs_test;

/// How many coordinates of a point of the unit cube are 0 or 1 (to round-off).
int CoordinatesOnTheCubeBoundary(const double x[3])
{
  int count = 0;
  for (int k = 0; k < 3; ++k)
  {
    count += std::abs(x[k]) < 1e-12 || std::abs(x[k] - 1.0) < 1e-12;
  }
  return count;
}

/// Elevates the unit cube mesh to `order`, smooths it, and checks the output against the
/// cube's closed form: every node classified on a face (curve) has one (two) coordinates on the
/// cube's boundary, interior nodes none, and no cell is inverted.
void CheckCube(const std::string& mesh, int order, int lagrangeType)
{
  const std::string step = DataPath("tiny_box.step");
  auto linear = ReadMesh(DataPath(mesh), step);
  ASSERT_NE(linear, nullptr);
  auto elevated = Elevate(linear, step, order);
  ASSERT_NE(elevated, nullptr);
  const vtkIdType points = elevated->GetNumberOfPoints();

  const SmoothingRun run = Smooth(elevated, step, false);
  ASSERT_TRUE(run.Ok) << run.LastError;
  EXPECT_EQ(run.Errors, 0) << run.LastError;
  EXPECT_EQ(elevated->GetNumberOfPoints(), points); // the input is not modified
  ASSERT_EQ(run.Grid->GetNumberOfCells(), linear->GetNumberOfCells());
  ASSERT_EQ(run.Grid->GetNumberOfPoints(), points);
  for (vtkIdType c = 0; c < run.Grid->GetNumberOfCells(); ++c)
  {
    EXPECT_EQ(run.Grid->GetCellType(c), lagrangeType) << "cell " << c;
  }
  vtkDataArray* dimension = run.Grid->GetPointData()->GetArray("CADEntityDimension");
  ASSERT_NE(dimension, nullptr);
  for (vtkIdType p = 0; p < points; ++p)
  {
    const int d = static_cast<int>(dimension->GetComponent(p, 0));
    double x[3];
    run.Grid->GetPoint(p, x);
    EXPECT_EQ(CoordinatesOnTheCubeBoundary(x), 3 - d) << "point " << p << " dimension " << d;
  }
  const QualitySummary quality = Summarize(run.Grid);
  ASSERT_TRUE(quality.Valid);
  EXPECT_EQ(quality.Inverted, 0);
  EXPECT_GT(quality.Minimum, 0.5);
}
} // namespace

// 27-node hexahedra: more nodes than the 8 of a linear cell, so the smoother's canonical cell
// order (which sorts cells by their node ids) must not assume at most 8 (it overflowed a stack
// array on the elevated gear and crashed).
TEST(HighOrderPipeline, ElevatedHexahedraAreSmoothedOnTheCube)
{
  CheckCube("tiny_box.msh", 2, VTK_LAGRANGE_HEXAHEDRON);
}

TEST(HighOrderPipeline, ElevatedTetrahedraAreSmoothedOnTheCube)
{
  CheckCube("tiny_box_tet.msh", 3, VTK_LAGRANGE_TETRAHEDRON);
}
