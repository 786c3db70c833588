// Algorithm 1 on wedges and pyramids mixed with hexahedra: the unit-cube model meshed with
// 4 x 4 x 4 cells of which some rows are split into two wedges each and, in a checkerboard, others
// into six pyramids around a new centre node. Every non-vertex node is randomized on its entity;
// the smoother must give a mesh without inverted cells of any type, every node on its entity.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsDistortion.h"
#include "hcsHierarchicalSmoother.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace
{

double MinimumDeterminant(const hcs::SmoothingMesh& mesh,
  hcs::ElementType type,
  const long long* nodes)
{
  const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(type);
  std::vector<double> X;
  for (int a = 0; a < ref.NumberOfNodes(); ++a)
  {
    X.insert(X.end(), mesh.Points.begin() + 3 * nodes[a], mesh.Points.begin() + 3 * nodes[a] + 3);
  }
  return hcs::ElementMinimumDeterminant(ref, X.data());
}

// VTK's orientation, computed here independently of the core: a wedge is positive when
// (3, 4, 5) lies on the side the right-hand normal of (0, 1, 2) points to, a pyramid when the apex
// lies on the side of the normal of its base (0, 1, 2, 3) (Verdict's positive volumes; the
// triple product of the first corner's edges suffices for the near-regular cells built here).
double VTKOrientation(const hcs::SmoothingMesh& mesh,
  hcs::ElementType type,
  const std::vector<long long>& nodes)
{
  auto P = [&](int a) { return mesh.Points.data() + 3 * nodes[static_cast<std::size_t>(a)]; };
  auto edge = [&](int a, int b) {
    return hcs_test::Vec3{ P(b)[0] - P(a)[0], P(b)[1] - P(a)[1], P(b)[2] - P(a)[2] };
  };
  const bool wedge = type == hcs::ElementType::Wedge;
  const hcs_test::Vec3 u = edge(0, 1);
  const hcs_test::Vec3 v = edge(0, wedge ? 2 : 3);
  const hcs_test::Vec3 w = edge(0, wedge ? 3 : 4);
  return (u[1] * v[2] - u[2] * v[1]) * w[0] + (u[2] * v[0] - u[0] * v[2]) * w[1] +
         (u[0] * v[1] - u[1] * v[0]) * w[2];
}

void AddCell(hcs::SmoothingMesh& mesh, hcs::ElementType type, std::vector<long long> nodes)
{
  // Orientation by construction would need VTK's face conventions spelled out for each way a
  // hexahedron is split; instead the cell is flipped (base order reversed) if VTK would call it
  // negative. The core must then see every cell valid (checked by the test).
  if (type != hcs::ElementType::Hexahedron && VTKOrientation(mesh, type, nodes) <= 0.0)
  {
    if (type == hcs::ElementType::Wedge)
    {
      std::swap(nodes[1], nodes[2]);
      std::swap(nodes[4], nodes[5]);
    }
    else
    {
      std::swap(nodes[1], nodes[3]);
    }
  }
  mesh.CellConnectivity.insert(mesh.CellConnectivity.end(), nodes.begin(), nodes.end());
  mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
  mesh.CellTypes.push_back(type);
}

/// Rows of cells along y with (i + k) % 3 == 0 become wedges (their triangles on the y faces,
/// so neighbours along the row match and the row ends on the boundary); of the others, those
/// with i + j + k even become six pyramids around a centre node, the rest stay hexahedra.
hcs::SmoothingMesh MakeMixedCubeMesh(int n, std::array<long long, 6>& counts)
{
  const hcs::SmoothingMesh hexes = hcs_test::MakeCubeMesh(n);
  hcs::SmoothingMesh mesh = hexes;
  mesh.CellOffsets = { 0 };
  mesh.CellConnectivity.clear();
  mesh.CellTypes.clear();
  long long cell = 0;
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i, ++cell)
      {
        const long long* h = hexes.CellConnectivity.data() + hexes.CellOffsets[cell];
        if ((i + k) % 3 == 0)
        {
          AddCell(mesh, hcs::ElementType::Wedge, { h[0], h[1], h[5], h[3], h[2], h[6] });
          AddCell(mesh, hcs::ElementType::Wedge, { h[0], h[5], h[4], h[3], h[6], h[7] });
        }
        else if ((i + j + k) % 2 == 0)
        {
          double centre[3] = { 0, 0, 0 };
          for (int a = 0; a < 8; ++a)
          {
            for (int d = 0; d < 3; ++d)
            {
              centre[d] += hexes.Points[3 * h[a] + d] / 8.0;
            }
          }
          const long long c = mesh.NumberOfNodes();
          mesh.Points.insert(mesh.Points.end(), centre, centre + 3);
          mesh.NodeDimension.push_back(3);
          mesh.NodeTag.push_back(1);
          mesh.NodeParameters.insert(mesh.NodeParameters.end(), { 0.0, 0.0 });
          const int faces[6][4] = { { 0, 1, 2, 3 },
            { 4, 5, 6, 7 },
            { 0, 1, 5, 4 },
            { 1, 2, 6, 5 },
            { 2, 3, 7, 6 },
            { 3, 0, 4, 7 } };
          for (const auto& f : faces)
          {
            AddCell(mesh, hcs::ElementType::Pyramid, { h[f[0]], h[f[1]], h[f[2]], h[f[3]], c });
          }
        }
        else
        {
          AddCell(mesh, hcs::ElementType::Hexahedron, { h, h + 8 });
        }
      }
    }
  }
  counts.fill(0);
  for (const hcs::ElementType type : mesh.CellTypes)
  {
    ++counts[static_cast<std::size_t>(type)];
  }
  return mesh;
}

long long CountInverted(const hcs::SmoothingMesh& mesh)
{
  long long inverted = 0;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    const long long* nodes = mesh.CellConnectivity.data() + mesh.CellOffsets[c];
    inverted += MinimumDeterminant(mesh, mesh.CellTypes[c], nodes) <= 0.0 ? 1 : 0;
  }
  return inverted;
}

} // namespace

TEST(HierarchicalSmoother, TangledMixedHexWedgePyramidMeshIsUntangled)
{
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 4;
  std::array<long long, 6> counts;
  hcs::SmoothingMesh mesh = MakeMixedCubeMesh(n, counts);
  ASSERT_TRUE(hcs::ValidateSmoothingMesh(mesh).empty()) << hcs::ValidateSmoothingMesh(mesh);
  // Built in VTK's orientation: the core must agree that every cell is valid.
  EXPECT_EQ(CountInverted(mesh), 0) << "the untangled construction must be valid";
  EXPECT_GT(counts[static_cast<int>(hcs::ElementType::Wedge)], 10);
  EXPECT_GT(counts[static_cast<int>(hcs::ElementType::Pyramid)], 10);
  EXPECT_GT(counts[static_cast<int>(hcs::ElementType::Hexahedron)], 10);

  const hcs::SmoothingMesh valid = mesh;
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.45, 0.45, 0.45, 3);
  const long long tangled = CountInverted(mesh);
  ASSERT_GT(tangled, 10);

  const hcs::HierarchicalSmoother smoother(&model, hcs::SmootherOptions{});
  const hcs::SmootherResult result = smoother.Run(mesh);
  ASSERT_FALSE(result.History.empty()) << result.Message;
  std::printf("mixed mesh: %lld hexahedra, %lld wedges, %lld pyramids; %lld inverted -> %lld, "
              "minimum quality %.4f, mean %.4f, %zu sweeps\n",
    counts[static_cast<int>(hcs::ElementType::Hexahedron)],
    counts[static_cast<int>(hcs::ElementType::Wedge)],
    counts[static_cast<int>(hcs::ElementType::Pyramid)],
    tangled,
    CountInverted(mesh),
    result.History.back().MinimumQuality,
    result.History.back().MeanQuality,
    result.History.size() - 1);
  EXPECT_EQ(CountInverted(mesh), 0);
  EXPECT_EQ(result.History.back().InvertedCount, 0);
  EXPECT_GT(result.History.back().MinimumQuality, 0.3);
  for (long long v = 0; v < mesh.NumberOfNodes(); ++v)
  {
    const auto i = static_cast<std::size_t>(v);
    const double* p = mesh.Points.data() + 3 * v;
    const double* q = mesh.NodeParameters.data() + 2 * v;
    if (mesh.NodeDimension[i] == 0)
    {
      for (int d = 0; d < 3; ++d)
      {
        EXPECT_EQ(p[d], valid.Points[3 * v + d]) << "vertex node " << v;
      }
    }
    else if (mesh.NodeDimension[i] == 1)
    {
      const hcs_test::Vec3 x = model.CurvePoint(mesh.NodeTag[i], q[0]);
      EXPECT_NEAR(std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]), 0.0, 1e-12) << v;
    }
    else if (mesh.NodeDimension[i] == 2)
    {
      const hcs_test::Vec3 x = model.SurfacePoint(mesh.NodeTag[i], q[0], q[1]);
      EXPECT_NEAR(std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]), 0.0, 1e-12) << v;
    }
  }
}
