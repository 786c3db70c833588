// CurveBrackets: a curve node may move only strictly between its neighbours along the curve (the
// next curve nodes, or the CAD vertex at the edge's end), on the unit-square quad mesh whose
// bottom edge y = 0 carries nodes at t = i / n; a node whose neighbours are both on one side (a
// swapped input) is left free in the whole edge range, a node with a single known neighbour is
// bounded by it and the edge's end; a periodic edge brackets across its seam; a node pulled
// towards its neighbour visit after visit never comes closer than the floor (5 % of their gap on
// the input mesh), and one already closer may only move away.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsCurveBracket.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
constexpr int N = 4;

long long BottomNode(int i)
{
  return i; // row j = 0 of MakeSquareQuadMesh: nodes 0..N
}
} // namespace

TEST(CurveBracket, NodesStayBetweenTheirNeighbours)
{
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitSquareModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(N);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  std::vector<long long> curveNodes;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    if (mesh.NodeDimension[static_cast<std::size_t>(n)] == 1)
    {
      curveNodes.push_back(n);
    }
  }
  const hcs::CurveBrackets brackets = hcs::CurveBrackets::Build(mesh, topology, model, curveNodes);
  const int tag = mesh.NodeTag[static_cast<std::size_t>(BottomNode(1))];
  const hcs::ParameterRange edge = model.CurveRange(tag);
  ASSERT_EQ(edge.Min, 0.0);
  ASSERT_EQ(edge.Max, 1.0);

  // Middle node 2 (t = 0.5): between nodes 1 and 3 (t = 0.25, 0.75), less the floor (5 % of
  // the input gap, larger than the margin of 1 % of the current gap).
  const double* t = mesh.NodeParameters.data();
  hcs::ParameterRange r = brackets.Bracket(BottomNode(2), t[2 * BottomNode(2)], t, edge);
  EXPECT_NEAR(r.Min, 0.25 + 0.05 * 0.25, 1e-15);
  EXPECT_NEAR(r.Max, 0.75 - 0.05 * 0.25, 1e-15);
  EXPECT_FALSE(r.Periodic);
  // Node 1: its lower neighbour is the CAD vertex at t = 0.
  r = brackets.Bracket(BottomNode(1), t[2 * BottomNode(1)], t, edge);
  EXPECT_NEAR(r.Min, 0.0 + 0.05 * 0.25, 1e-15);
  EXPECT_NEAR(r.Max, 0.5 - 0.05 * 0.25, 1e-15);
  // Without the floor, the margin of the current gaps alone.
  r = brackets.Bracket(BottomNode(2), 0.5, t, edge, 0.01, 0.0);
  EXPECT_NEAR(r.Min, 0.25 + 0.01 * 0.25, 1e-15);
  EXPECT_NEAR(r.Max, 0.75 - 0.01 * 0.25, 1e-15);

  // A CAD vertex that is not recognised as the edge's end (here: moved off it) leaves node 1
  // with one neighbour: it is bounded by node 2 above and by the edge's end below.
  {
    hcs::SmoothingMesh moved = mesh;
    moved.Points[3 * BottomNode(0) + 1] += 0.01;
    const hcs::CurveBrackets oneSided =
      hcs::CurveBrackets::Build(moved, topology, model, curveNodes);
    r = oneSided.Bracket(BottomNode(1), 0.25, moved.NodeParameters.data(), edge);
    EXPECT_EQ(r.Min, edge.Min);
    EXPECT_NEAR(r.Max, 0.5 - 0.05 * 0.25, 1e-15);
  }

  // Swap nodes 1 and 2 along the curve: node 2 now sits at t = 0.25 with both neighbours
  // (1 at 0.5, 3 at 0.75) above it, so it is free to travel back across node 1.
  mesh.NodeParameters[2 * BottomNode(1)] = 0.5;
  mesh.NodeParameters[2 * BottomNode(2)] = 0.25;
  r = brackets.Bracket(BottomNode(2), 0.25, mesh.NodeParameters.data(), edge);
  EXPECT_EQ(r.Min, edge.Min);
  EXPECT_EQ(r.Max, edge.Max);
}

TEST(CurveBracket, PeriodicEdgeBracketsAcrossTheSeam)
{
  // A ring of 8 quads around a circle (a closed edge with one CAD vertex at t = 0 = 2 pi). The
  // curve node next to the seam is bracketed by the vertex on the far side of the seam.
  hcs_test::AnalyticModel model;
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, 1.0));
  model.Vertices.push_back({ 1, 0, 0 });
  const hcs::ParameterRange edge = model.CurveRange(1);
  ASSERT_TRUE(edge.Periodic);
  const double period = edge.Max - edge.Min;
  hcs::SmoothingMesh mesh;
  mesh.Dimension = 2;
  const int n = 8;
  for (int k = 0; k < n; ++k)
  {
    const double a = period * k / n;
    for (const double radius : { 1.0, 0.5 })
    {
      mesh.Points.insert(mesh.Points.end(), { radius * std::cos(a), radius * std::sin(a), 0.0 });
      const bool onCurve = radius == 1.0;
      mesh.NodeDimension.push_back(onCurve ? (k == 0 ? 0 : 1) : 3);
      mesh.NodeTag.push_back(1);
      mesh.NodeParameters.insert(mesh.NodeParameters.end(), { onCurve ? edge.Min + a : 0.0, 0.0 });
    }
  }
  mesh.CellOffsets = { 0 };
  for (int k = 0; k < n; ++k)
  {
    const long long o0 = 2 * k, i0 = 2 * k + 1, o1 = 2 * ((k + 1) % n), i1 = 2 * ((k + 1) % n) + 1;
    mesh.CellConnectivity.insert(mesh.CellConnectivity.end(), { i0, o0, o1, i1 });
    mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
    mesh.CellTypes.push_back(hcs::ElementType::Quadrilateral);
  }
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  const long long last = 2 * (n - 1); // the curve node at 7/8 of the turn
  const hcs::CurveBrackets brackets = hcs::CurveBrackets::Build(mesh, topology, model, { last });
  const double t = mesh.NodeParameters[2 * last];
  const hcs::ParameterRange r = brackets.Bracket(last, t, mesh.NodeParameters.data(), edge);
  const double gap = period / n;
  EXPECT_NEAR(r.Min, t - gap + 0.05 * gap, 1e-12);
  EXPECT_NEAR(r.Max, t + gap - 0.05 * gap, 1e-12) << "the vertex beyond the seam bounds it";
  EXPECT_FALSE(r.Periodic);
}

// The collapse of the campaign's fig1 and toy block cases: the objective of an inverted cell
// falls as the cell shrinks, so a visit moves the node as far towards its neighbour as the
// bracket lets it, visit after visit. With the margin alone the gap shrinks to 1 % at each
// visit (1e-40 of it after 20); the floor keeps it at 5 % of the input gap.
TEST(CurveBracket, ANodePulledTowardsItsNeighbourStopsAtTheFloor)
{
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitSquareModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(N);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  const long long node = BottomNode(2);
  const hcs::CurveBrackets brackets = hcs::CurveBrackets::Build(mesh, topology, model, { node });
  const hcs::ParameterRange edge = model.CurveRange(mesh.NodeTag[static_cast<std::size_t>(node)]);
  double* t = mesh.NodeParameters.data();
  for (int visit = 0; visit < 20; ++visit)
  {
    t[2 * node] = brackets.Bracket(node, t[2 * node], t, edge).Max;
  }
  EXPECT_NEAR(0.75 - t[2 * node], 0.05 * 0.25, 1e-12) << "node 3 is at t = 0.75";

  // Its neighbour came closer than the floor (another node's move, or the input): the node may
  // move away from it, not towards it.
  t[2 * node] = 0.5;
  t[2 * BottomNode(3)] = 0.501;
  const hcs::ParameterRange r = brackets.Bracket(node, 0.5, t, edge);
  EXPECT_EQ(r.Max, 0.5);
  EXPECT_NEAR(r.Min, 0.25 + 0.05 * 0.25, 1e-15);
}
