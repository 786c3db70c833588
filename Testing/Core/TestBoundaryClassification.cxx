// A node on the boundary of the mesh classified as interior is an input error named before the
// run (hcsBoundaryClassification.h), for volume meshes (boundary faces) and planar meshes
// (boundary edges); frozen nodes are exempt; correctly classified meshes pass.
#include "TestHierarchicalSmootherGeometry.h"
#include "hcsHighOrderTestModels.h"

#include "hcsBoundaryClassification.h"
#include "hcsDegreeElevation.h"
#include "hcsHierarchicalSmoother.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>

namespace
{

// The first node of dimension `from` whose index is at least `start`.
long long NodeOfDimension(const hcs::SmoothingMesh& mesh, int from, long long start = 0)
{
  for (long long n = start; n < mesh.NumberOfNodes(); ++n)
  {
    if (mesh.NodeDimension[static_cast<std::size_t>(n)] == from)
    {
      return n;
    }
  }
  return -1;
}

/// Marks boundary node `node` interior and returns the check's message, which must name it as
/// the only such node.
std::string MarkInteriorAndCheck(hcs::SmoothingMesh& mesh, long long node)
{
  mesh.NodeDimension[static_cast<std::size_t>(node)] = 3;
  const std::string message = hcs::CheckBoundaryClassification(mesh);
  EXPECT_NE(
    message.find("node " + std::to_string(node) + " is classified as interior"), std::string::npos)
    << message;
  EXPECT_NE(message.find("(1 such node)"), std::string::npos) << message;
  return message;
}

TEST(BoundaryClassification, ClassifiedMeshesPass)
{
  EXPECT_EQ(hcs::CheckBoundaryClassification(hcs_test::MakeCubeMesh(3)), "");
  EXPECT_EQ(hcs::CheckBoundaryClassification(hcs_test::MakeCubeMesh(3, true)), "");
  EXPECT_EQ(hcs::CheckBoundaryClassification(hcs_test::MakeSquareQuadMesh(4)), "");
}

TEST(BoundaryClassification, SurfaceNodeMarkedInteriorIsNamed)
{
  for (bool tetrahedra : { false, true })
  {
    hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(3, tetrahedra);
    const long long node = NodeOfDimension(mesh, 2);
    ASSERT_GE(node, 0);
    const std::string message = MarkInteriorAndCheck(mesh, node);
    // The smoother refuses the mesh with that message, before any sweep.
    const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
    const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, {}).Run(mesh);
    EXPECT_TRUE(result.History.empty());
    EXPECT_EQ(result.Message, message);
    // Frozen (a ghost node of a piece, a pinned node): exempt.
    mesh.Frozen.assign(static_cast<std::size_t>(mesh.NumberOfNodes()), 0);
    mesh.Frozen[static_cast<std::size_t>(node)] = 1;
    EXPECT_EQ(hcs::CheckBoundaryClassification(mesh), "");
  }
}

TEST(BoundaryClassification, CurveAndVertexNodesMarkedInteriorAreCounted)
{
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(2);
  const long long curve = NodeOfDimension(mesh, 1);
  const long long vertex = NodeOfDimension(mesh, 0);
  ASSERT_GE(curve, 0);
  ASSERT_GE(vertex, 0);
  mesh.NodeDimension[static_cast<std::size_t>(curve)] = 3;
  mesh.NodeDimension[static_cast<std::size_t>(vertex)] = 3;
  const std::string message = hcs::CheckBoundaryClassification(mesh);
  EXPECT_NE(
    message.find("node " + std::to_string(std::min(curve, vertex)) + " "), std::string::npos)
    << message;
  EXPECT_NE(message.find("(2 such nodes)"), std::string::npos) << message;
}

// Lagrange cells: the edge and face nodes of a boundary face are on the boundary too (the
// faces are found by their corners, which alone would miss them).
TEST(BoundaryClassification, LagrangeEdgeAndFaceNodesMarkedInteriorAreNamed)
{
  const hcs_test::AnalyticModel model = hcs_highorder_test::CubeModel();
  for (bool tetrahedra : { false, true })
  {
    for (int order : { 2, 3 })
    {
      SCOPED_TRACE(
        std::string(tetrahedra ? "tetrahedra" : "hexahedra") + " order " + std::to_string(order));
      const hcs::SmoothingMesh linear = hcs_test::MakeCubeMesh(3, tetrahedra);
      hcs::DegreeElevationOptions options;
      options.Order = order;
      const hcs::DegreeElevationResult elevated = hcs::ElevateDegree(linear, model, options);
      ASSERT_TRUE(elevated.Message.empty()) << elevated.Message;
      EXPECT_EQ(hcs::CheckBoundaryClassification(elevated.Mesh), "");
      // A new node (not a corner) on a CAD curve and one on a CAD surface, each alone.
      for (int dimension : { 1, 2 })
      {
        hcs::SmoothingMesh mesh = elevated.Mesh;
        const long long node = NodeOfDimension(mesh, dimension, linear.NumberOfNodes());
        ASSERT_GE(node, 0);
        MarkInteriorAndCheck(mesh, node);
      }
    }
  }
}

TEST(BoundaryClassification, PlanarMeshBoundaryNodeMarkedInteriorIsNamed)
{
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(3);
  const long long node = NodeOfDimension(mesh, 1);
  ASSERT_GE(node, 0);
  mesh.NodeDimension[static_cast<std::size_t>(node)] = 2; // the interior of a planar mesh
  const std::string message = hcs::CheckBoundaryClassification(mesh);
  EXPECT_NE(
    message.find("node " + std::to_string(node) + " is classified as interior"), std::string::npos)
    << message;
  EXPECT_NE(message.find("an edge of cell"), std::string::npos) << message;
}

// The check pairs faces in passes over ranges of their smallest corner (to bound its memory):
// the message is the same for any pass size, down to the faces of one node per pass, on linear
// and on Lagrange cells (whose edge and face nodes come from the face's cell and local face).
TEST(BoundaryClassification, PassesDoNotChangeTheResult)
{
  const hcs_test::AnalyticModel model = hcs_highorder_test::CubeModel();
  for (bool tetrahedra : { false, true })
  {
    for (int order : { 1, 2 })
    {
      SCOPED_TRACE(
        std::string(tetrahedra ? "tetrahedra" : "hexahedra") + " order " + std::to_string(order));
      hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(4, tetrahedra);
      if (order > 1)
      {
        hcs::DegreeElevationOptions options;
        options.Order = order;
        hcs::DegreeElevationResult elevated = hcs::ElevateDegree(mesh, model, options);
        ASSERT_TRUE(elevated.Message.empty()) << elevated.Message;
        mesh = std::move(elevated.Mesh);
      }
      EXPECT_EQ(hcs::CheckBoundaryClassification(mesh, nullptr, 1), "");
      // Every boundary node (every node the mesh classifies below dimension 3, with Lagrange
      // cells their edge and face nodes too) marked interior: all of them must be counted, the
      // smallest named, whatever the passes; a pass that loses faces loses nodes.
      long long boundary = 0;
      long long first = -1;
      for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
      {
        int& dimension = mesh.NodeDimension[static_cast<std::size_t>(n)];
        if (dimension < 3)
        {
          dimension = 3;
          first = first < 0 ? n : first;
          ++boundary;
        }
      }
      const std::string whole = hcs::CheckBoundaryClassification(mesh, nullptr, 1u << 30);
      EXPECT_NE(whole.find("node " + std::to_string(first) + " is"), std::string::npos) << whole;
      EXPECT_NE(whole.find("(" + std::to_string(boundary) + " such nodes)"), std::string::npos)
        << whole;
      for (std::size_t perPass :
        { std::size_t(1), std::size_t(7), std::size_t(100), std::size_t(0) })
      {
        EXPECT_EQ(hcs::CheckBoundaryClassification(mesh, nullptr, perPass), whole) << perPass;
      }
    }
  }
}

} // namespace
