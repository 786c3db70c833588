// The paper's Table 2 (Sec. 6.2) on Data/toy_block, step by step through the VTK classes as
// hcsmooth --order 4 runs them: the linear mesh smoothed, raised to order 4 onto the CAD
// (vtkCADDegreeElevation), smoothed again as a curved mesh (at most HighOrderSweeps sweeps).
// Prints the four columns and asserts what each step must give (no figures hard-coded): the
// linear tangle goes, the elevated nodes lie on the CAD, the high-order smoother leaves fewer
// cells not proved valid than the elevated mesh has and raises its mean, with every node on its
// entity, the CAD vertices untouched and the input unmodified. Also gmsh's own order-4 mesh of
// the tangled block (toy_block_p4.msh): no more cells not proved valid and a higher mean. What
// these do not reach (0 inverted at order 4; theory-high-order.md, section 7) is printed, not
// asserted.
#include "hcsHighOrderTestUtilities.h"
#include "hcsJacobianValidity.h"

#include <gtest/gtest.h>
#include <vtkCellType.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
using namespace hcs_test;

// Sweeps of the order-4 smoother: enough for the untangling penalty to act after the paper's
// objective stalls (hcsDeterminantPenalty.h), short enough for CTest (each sweep of the
// 104-cell order-4 block takes seconds).
constexpr int HighOrderSweeps = 20;

/// Curve and surface nodes on the CAD: the image of their stored parameters to round-off, and
/// curve nodes on their (trimmed) edges. The distance of surface nodes to their TRIMMED face is
/// printed, not asserted: raised to order 4, side-face nodes of this block fall into the gap of
/// the overhanging spline (on the plane, outside its trimmed face; theory-high-order.md,
/// section 7), and the smoother slides them on the surface, not inside its trim.
void ExpectOnTheCAD(const OCCTReference& reference, vtkUnstructuredGrid* grid, const char* what)
{
  SCOPED_TRACE(what);
  const double tolerance = 1e-9 * reference.ModelSize();
  const CADDeviation parameters = reference.ParameterDeviation(grid);
  const CADDeviation position = reference.PositionDeviation(grid);
  EXPECT_EQ(parameters.BadTags, 0);
  EXPECT_EQ(position.BadTags, 0);
  EXPECT_GT(parameters.Checked[1], 0);
  EXPECT_GT(parameters.Checked[2], 0);
  EXPECT_LE(parameters.Maximum[1], tolerance) << "curve node " << parameters.Worst[1];
  EXPECT_LE(parameters.Maximum[2], tolerance) << "surface node " << parameters.Worst[2];
  EXPECT_LE(position.Maximum[1], tolerance) << "curve node " << position.Worst[1];
  std::printf("%s: nodes vs their parameters' image: curves %.3g, surfaces %.3g; distance to "
              "the trimmed entity: curves %.3g, surfaces %.3g (model size %.3g)\n",
    what,
    parameters.Maximum[1],
    parameters.Maximum[2],
    position.Maximum[1],
    position.Maximum[2],
    reference.ModelSize());
}

/// The cells the certificate does not prove valid, split by why: a negative det J at a lattice
/// point of the certificate (truly inverted) or undecided within its subdivision budget. Lagrange
/// hexahedra only (every cell of these meshes). Computed from the points here, independently of
/// the quality filter's Inverted array.
struct InvertedCells
{
  long long AtSamples = 0;
  long long Undecided = 0;
  long long Hexahedra = 0;
};

InvertedCells CountInverted(vtkUnstructuredGrid* grid)
{
  InvertedCells counts;
  std::vector<double> X;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    grid->GetCellPoints(c, count, ids);
    const int p = static_cast<int>(std::lround(std::cbrt(static_cast<double>(count)))) - 1;
    if (grid->GetCellType(c) != VTK_LAGRANGE_HEXAHEDRON || (p + 1) * (p + 1) * (p + 1) != count)
    {
      continue;
    }
    ++counts.Hexahedra;
    X.resize(static_cast<std::size_t>(3 * count));
    for (vtkIdType i = 0; i < count; ++i)
    {
      grid->GetPoint(ids[i], X.data() + 3 * i);
    }
    const hcs::JacobianVerdict verdict =
      hcs::JacobianValidity::Get(hcs::ElementType::Hexahedron, p).Certify(X.data()).Verdict;
    counts.AtSamples += verdict == hcs::JacobianVerdict::Inverted ? 1 : 0;
    counts.Undecided += verdict == hcs::JacobianVerdict::Undecided ? 1 : 0;
  }
  return counts;
}

void PrintInverted(const char* what, const InvertedCells& counts)
{
  std::printf("%s: %lld of %lld hexahedra not proved valid: %lld with a negative det J at a "
              "certificate lattice point, %lld undecided\n",
    what,
    counts.AtSamples + counts.Undecided,
    counts.Hexahedra,
    counts.AtSamples,
    counts.Undecided);
}

/// Checks a high-order smoothing run of `input`: nodes on the CAD, CAD vertices fixed, the
/// input untouched; returns the output's quality.
QualitySummary CheckHighOrderRun(vtkUnstructuredGrid* input,
  const SmoothingRun& run,
  const OCCTReference& reference,
  const GridSnapshot& before)
{
  EXPECT_TRUE(run.Ok) << run.LastError;
  EXPECT_EQ(run.Errors, 0) << run.LastError;
  for (const std::string& violation : OutputContractViolations(input, run))
  {
    ADD_FAILURE() << violation;
  }
  ExpectOnTheCAD(reference, run.Grid, "smoothed");
  EXPECT_EQ(CountMovedVertexNodes(input, run.Grid), 0);
  EXPECT_TRUE(GridSnapshot(input) == before) << "the filter modified its input";
  return Summarize(run.Grid);
}

TEST(HighOrderToyBlock, Table2AnalogueOnTheToyBlock)
{
  const std::string step = DataPath("toy_block.step");
  const OCCTReference reference(step);
  ASSERT_TRUE(reference.IsLoaded());
  auto input = ReadMesh(DataPath("toy_block.msh"), step);
  ASSERT_TRUE(input);

  // Column 1 -> 2: the linear smoother.
  const SmoothingRun linear = Smooth(input, step, false);
  ASSERT_TRUE(linear.Ok) << linear.LastError;
  const QualitySummary original = Summarize(WithQuality(input));
  const QualitySummary smoothed = Summarize(linear.Grid);

  // Column 3: raised to order 4, the new curve and surface nodes on the CAD.
  auto elevated = Elevate(linear.Grid, step, 4);
  ASSERT_TRUE(elevated);
  ExpectOnTheCAD(reference, elevated, "elevated");
  const QualitySummary raised = Summarize(WithQuality(elevated));

  // Column 4: the high-order smoother.
  const GridSnapshot elevatedBefore(elevated);
  const SmoothingRun curved = Smooth(elevated, step, false, HighOrderSweeps);
  const QualitySummary final = CheckHighOrderRun(elevated, curved, reference, elevatedBefore);

  PrintTableHeader("Table 2 analogue, toy block (toy_block.msh, then order 4)");
  PrintTableRow("linear, original", original);
  PrintTableRow("linear, smoothed", smoothed, linear.Seconds);
  PrintTableRow("order 4, from the smoothed mesh", raised);
  PrintTableRow("order 4, high-order smoother", final, curved.Seconds);
  const InvertedCells raisedCells = CountInverted(elevated);
  const InvertedCells finalCells = CountInverted(curved.Grid);
  PrintInverted("order 4, from the smoothed mesh", raisedCells);
  PrintInverted("order 4, high-order smoother", finalCells);

  ASSERT_TRUE(original.Valid && smoothed.Valid && raised.Valid && final.Valid);
  EXPECT_EQ(original.Count, 104);
  EXPECT_EQ(CountInvertedByCornerJacobians(input), 12);
  EXPECT_EQ(smoothed.Inverted, 0);
  EXPECT_GT(smoothed.Minimum, original.Minimum);
  EXPECT_GT(smoothed.Mean, original.Mean);
  EXPECT_EQ(raised.Count, 104);
  EXPECT_GT(raised.Inverted, 0) << "the overhanging spline folds the elevated mesh";
  EXPECT_LT(final.Inverted, raised.Inverted);
  EXPECT_GT(final.Mean, raised.Mean);
  // The quality filter's Inverted is the certificate's "not proved valid".
  EXPECT_EQ(raisedCells.Hexahedra, 104);
  EXPECT_EQ(raisedCells.AtSamples + raisedCells.Undecided, raised.Inverted);
  EXPECT_EQ(finalCells.AtSamples + finalCells.Undecided, final.Inverted);
}

TEST(HighOrderToyBlock, GmshOrderFourMeshKeepsTheGuardsPromiseAndImproves)
{
  const std::string step = DataPath("toy_block.step");
  const OCCTReference reference(step);
  ASSERT_TRUE(reference.IsLoaded());
  auto input = ReadMesh(DataPath("toy_block_p4.msh"), step);
  ASSERT_TRUE(input);
  const GridSnapshot before(input);
  const SmoothingRun run = Smooth(input, step, false, HighOrderSweeps);
  const QualitySummary original = Summarize(WithQuality(input));
  const QualitySummary final = CheckHighOrderRun(input, run, reference, before);
  PrintTableHeader("gmsh's order-4 toy block (toy_block_p4.msh)");
  PrintTableRow("input", original);
  PrintTableRow("high-order smoother", final, run.Seconds);
  const InvertedCells originalCells = CountInverted(input);
  const InvertedCells finalCells = CountInverted(run.Grid);
  PrintInverted("gmsh's order 4 input", originalCells);
  PrintInverted("high-order smoother", finalCells);
  EXPECT_EQ(originalCells.AtSamples + originalCells.Undecided, original.Inverted);
  EXPECT_EQ(finalCells.AtSamples + finalCells.Undecided, final.Inverted);
  ASSERT_TRUE(original.Valid && final.Valid);
  // Not untangled (16 -> 16 in 20 sweeps on main a545e79 with the penalty after a stall;
  // theory-high-order.md, section 7): the count never grows and the mean rises.
  EXPECT_GT(original.Inverted, 0);
  EXPECT_LE(final.Inverted, original.Inverted);
  EXPECT_GT(final.Mean, original.Mean);
}
} // namespace
