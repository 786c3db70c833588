// The paper's Fig. 1 through the VTK filter: a planar face whose curved edges are split into
// equal-length intervals, so that the mapped mesh is tangled (quads: 8 inverted, triangles: 11).
// Smoothing with the boundary fixed cannot repair it as well as the hierarchical smoother, which
// also slides the boundary nodes along their CAD curves. Checked on quadrilaterals and triangles:
// the quality gain, the nodes staying on the CAD model (an OpenCASCADE reference independent of
// the smoother's parameters), CAD vertices untouched and the input left unmodified.
#include "hcsSmootherTestUtilities.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>

namespace
{
using namespace hcs_test;

const std::string Fig1Step = DataPath("fig1_face.step");

// One smoothing of each kind per mesh, shared by the tests of that mesh.
struct Fig1Case
{
  vtkSmartPointer<vtkUnstructuredGrid> Input;
  std::unique_ptr<GridSnapshot> InputBefore;
  SmoothingRun Fixed;
  SmoothingRun Hierarchical;
  QualitySummary InputQuality, FixedQuality, HierarchicalQuality;
};

const Fig1Case& Case(const std::string& msh)
{
  static std::map<std::string, Fig1Case> cases;
  auto found = cases.find(msh);
  if (found != cases.end())
  {
    return found->second;
  }
  Fig1Case& c = cases[msh];
  c.Input = ReadMesh(DataPath(msh), Fig1Step);
  if (!c.Input)
  {
    return c;
  }
  c.InputBefore = std::make_unique<GridSnapshot>(c.Input);
  c.Fixed = Smooth(c.Input, Fig1Step, true);
  c.Hierarchical = Smooth(c.Input, Fig1Step, false);
  c.InputQuality = Summarize(WithQuality(c.Input));
  c.FixedQuality = Summarize(c.Fixed.Grid);
  c.HierarchicalQuality = Summarize(c.Hierarchical.Grid);
  PrintTableHeader("Fig. 1, " + msh);
  PrintTableRow("(a) input", c.InputQuality);
  PrintTableRow("(b) fixed boundary", c.FixedQuality, c.Fixed.Seconds);
  PrintTableRow("(c) hierarchical", c.HierarchicalQuality, c.Hierarchical.Seconds);
  std::printf(
    "fixed: %lld sweeps, converged %lld; hierarchical: %lld sweeps, converged %lld (%s)\n",
    FieldInteger(c.Fixed.Grid, "SmootherSweeps"),
    FieldInteger(c.Fixed.Grid, "SmootherConverged"),
    FieldInteger(c.Hierarchical.Grid, "SmootherSweeps"),
    FieldInteger(c.Hierarchical.Grid, "SmootherConverged"),
    FieldString(c.Hierarchical.Grid, "SmootherMessage").c_str());
  return c;
}

const OCCTReference& Reference()
{
  static const OCCTReference reference(Fig1Step);
  return reference;
}

class SmootherFig1 : public ::testing::TestWithParam<std::string>
{
};

TEST_P(SmootherFig1, InputIsTangled)
{
  const Fig1Case& c = Case(GetParam());
  ASSERT_TRUE(c.Input);
  // The premise of the figure, by corner Jacobians independently of the quality filter.
  EXPECT_GT(CountInvertedByCornerJacobians(c.Input), 0);
  EXPECT_GT(c.InputQuality.Inverted, 0);
}

TEST_P(SmootherFig1, OutputsFollowTheContract)
{
  const Fig1Case& c = Case(GetParam());
  ASSERT_TRUE(c.Input);
  for (const SmoothingRun* run : { &c.Fixed, &c.Hierarchical })
  {
    for (const std::string& violation : OutputContractViolations(c.Input, *run))
    {
      ADD_FAILURE() << (run == &c.Fixed ? "fixed: " : "hierarchical: ") << violation;
    }
  }
}

TEST_P(SmootherFig1, HierarchicalUntanglesWhereFixedBoundaryCannot)
{
  const Fig1Case& c = Case(GetParam());
  ASSERT_TRUE(c.Input);
  ASSERT_TRUE(c.Fixed.Ok) << c.Fixed.LastError;
  ASSERT_TRUE(c.Hierarchical.Ok) << c.Hierarchical.LastError;
  ASSERT_TRUE(c.FixedQuality.Valid);
  ASSERT_TRUE(c.HierarchicalQuality.Valid);
  // Fig. 1(b): with the boundary fixed the mesh stays tangled or at least poorer than (c).
  EXPECT_TRUE(
    c.FixedQuality.Inverted > 0 || c.FixedQuality.Minimum < c.HierarchicalQuality.Minimum);
  // Fig. 1(c).
  EXPECT_EQ(c.HierarchicalQuality.Inverted, 0);
  EXPECT_EQ(CountInvertedByCornerJacobians(c.Hierarchical.Grid), 0);
  EXPECT_GT(c.HierarchicalQuality.Minimum, c.FixedQuality.Minimum);
  EXPECT_GT(c.HierarchicalQuality.Minimum, 0.0);
  // Whether 100 sweeps reach Tolerance is not the point of the figure (it is printed); the
  // flag must agree with the message and the history length, checked with the contract.
}

TEST_P(SmootherFig1, FixedBoundaryKeepsEveryBoundaryNode)
{
  const Fig1Case& c = Case(GetParam());
  ASSERT_TRUE(c.Input);
  ASSERT_TRUE(c.Fixed.Ok);
  vtkDataArray* dimension = c.Input->GetPointData()->GetArray("CADEntityDimension");
  ASSERT_NE(dimension, nullptr);
  long long boundary = 0, moved = 0, interiorMoved = 0;
  for (vtkIdType i = 0; i < c.Input->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    c.Input->GetPoint(i, a);
    c.Fixed.Grid->GetPoint(i, b);
    const bool same = a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
    if (dimension->GetTuple1(i) <= 1.0)
    {
      ++boundary;
      moved += same ? 0 : 1;
    }
    else
    {
      interiorMoved += same ? 0 : 1;
    }
  }
  EXPECT_GT(boundary, 0);
  EXPECT_EQ(moved, 0) << "boundary nodes moved by the fixed-boundary smoother";
  EXPECT_GT(interiorMoved, 0) << "the fixed-boundary smoother moved nothing";
}

TEST_P(SmootherFig1, BoundaryNodesStayOnTheirCurves)
{
  const Fig1Case& c = Case(GetParam());
  ASSERT_TRUE(c.Input);
  ASSERT_TRUE(c.Hierarchical.Ok);
  const OCCTReference& reference = Reference();
  ASSERT_TRUE(reference.IsLoaded());
  const double tolerance = 1e-9 * reference.ModelSize();

  // The reference is sharp enough: the input nodes (gmsh's, on the model to rounding) measure
  // far below the tolerance, and a curve node lifted by 100 tolerances off the plane is seen.
  const CADDeviation input = reference.PositionDeviation(c.Input);
  EXPECT_EQ(input.BadTags, 0);
  EXPECT_LE(input.Maximum[1], 0.01 * tolerance);
  vtkDataArray* dimension = c.Input->GetPointData()->GetArray("CADEntityDimension");
  vtkDataArray* tag = c.Input->GetPointData()->GetArray("CADEntityTag");
  for (vtkIdType i = 0; i < c.Input->GetNumberOfPoints(); ++i)
  {
    if (dimension->GetTuple1(i) == 1.0)
    {
      double p[3];
      c.Input->GetPoint(i, p);
      p[2] += 100 * tolerance;
      EXPECT_GT(
        reference.DistanceToEntity(1, static_cast<int>(tag->GetTuple1(i)), p), 50 * tolerance);
      break;
    }
  }

  const CADDeviation output = reference.PositionDeviation(c.Hierarchical.Grid);
  EXPECT_EQ(output.BadTags, 0);
  EXPECT_GT(output.Checked[1], 0);
  EXPECT_LE(output.Maximum[1], tolerance) << "curve node " << output.Worst[1];
  EXPECT_LE(output.Maximum[2], tolerance) << "face node " << output.Worst[2];
  const CADDeviation parameters = reference.ParameterDeviation(c.Hierarchical.Grid);
  EXPECT_EQ(parameters.BadTags, 0);
  EXPECT_LE(parameters.Maximum[1], tolerance) << "curve node " << parameters.Worst[1];
  std::printf("%s: model size %.6g, curve nodes %lld max distance %.3g (parameters %.3g)\n",
    GetParam().c_str(),
    reference.ModelSize(),
    output.Checked[1],
    output.Maximum[1],
    parameters.Maximum[1]);

  // The curve nodes did move (or this test would prove nothing about sliding).
  long long moved = 0;
  for (vtkIdType i = 0; i < c.Input->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    c.Input->GetPoint(i, a);
    c.Hierarchical.Grid->GetPoint(i, b);
    moved += dimension->GetTuple1(i) == 1.0 && (a[0] != b[0] || a[1] != b[1]) ? 1 : 0;
  }
  EXPECT_GT(moved, 0);
}

TEST_P(SmootherFig1, VertexNodesAndInputUnchanged)
{
  const Fig1Case& c = Case(GetParam());
  ASSERT_TRUE(c.Input);
  EXPECT_EQ(CountMovedVertexNodes(c.Input, c.Hierarchical.Grid), 0);
  EXPECT_EQ(CountMovedVertexNodes(c.Input, c.Fixed.Grid), 0);
  EXPECT_TRUE(GridSnapshot(c.Input) == *c.InputBefore) << "the filter modified its input";
}

INSTANTIATE_TEST_SUITE_P(Meshes,
  SmootherFig1,
  ::testing::Values(std::string("fig1_face.msh"), std::string("fig1_face_tri.msh")),
  [](const ::testing::TestParamInfo<std::string>& mesh)
  {
    return mesh.param == "fig1_face.msh" ? std::string("Quadrilaterals") : std::string("Triangles");
  });

} // namespace
