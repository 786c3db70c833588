// Whole-mesh quality from flat arrays: per-cell values, Table-1 statistics, and the mesh-level
// planar frame that detects inverted 2D cells in 3D space.
#include "hcsDistortionTestUtilities.h"
#include "hcsMeshQuality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace hcs;
using namespace hcs::testing;

namespace
{

struct FlatMesh
{
  std::vector<ElementType> Types;
  std::vector<long long> Offsets{ 0 };
  std::vector<long long> Connectivity;
  std::vector<double> Points;

  // Appends a cell with its own copy of the nodes (3D coordinates; 2D cells get z = 0 before
  // any transform).
  void Add(ElementType type, const std::vector<double>& X)
  {
    const int dim = ElementDimension(type);
    const long long first = static_cast<long long>(Points.size() / 3);
    for (int i = 0; i < ElementNodeCount(type); ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        Points.push_back(k < dim ? X[i * dim + k] : 0.0);
      }
      Connectivity.push_back(first + i);
    }
    Types.push_back(type);
    Offsets.push_back(static_cast<long long>(Connectivity.size()));
  }

  MeshView View() const
  {
    MeshView view;
    view.Types = Types.data();
    view.Offsets = Offsets.data();
    view.Connectivity = Connectivity.data();
    view.NumberOfCells = static_cast<long long>(Types.size());
    view.Points = Points.data();
    view.NumberOfPoints = static_cast<long long>(Points.size() / 3);
    return view;
  }
};

} // namespace

TEST(MeshQuality, PerCellValuesAndStatistics)
{
  std::mt19937 rng(31);
  FlatMesh mesh;
  std::vector<std::vector<double>> cells;
  const ElementType types[] = { ElementType::Tetrahedron,
    ElementType::Tetrahedron,
    ElementType::Tetrahedron,
    ElementType::Hexahedron,
    ElementType::Hexahedron,
    ElementType::Wedge,
    ElementType::Pyramid,
    ElementType::Tetrahedron };
  const bool inverted[] = { false, false, true, false, true, false, false, false };
  for (int c = 0; c < 8; ++c)
  {
    cells.push_back(RandomElement(ReferenceElement::Get(types[c]), inverted[c], rng));
    mesh.Add(types[c], cells.back());
  }
  const MeshQuality quality = EvaluateMeshQuality(mesh.View());
  ASSERT_EQ(quality.Quality.size(), 8u);
  for (int c = 0; c < 8; ++c)
  {
    const ElementQuality expected =
      EvaluateElementQuality(ReferenceElement::Get(types[c]), cells[c].data());
    EXPECT_EQ(quality.Quality[c], expected.Quality);
    EXPECT_EQ(quality.Inverted[c], inverted[c] ? 1 : 0);
    EXPECT_EQ(quality.MinimumScaledJacobian[c], expected.MinimumScaledJacobian);
    if (inverted[c])
    {
      EXPECT_EQ(quality.Quality[c], 0.0);
      EXPECT_TRUE(std::isinf(quality.Distortion[c]));
    }
  }
  // Statistics recomputed here with the one-pass formulas.
  auto check = [&](const QualityStatistics& stats, const std::vector<int>& members)
  {
    ASSERT_EQ(stats.Count, static_cast<long long>(members.size()));
    double sum = 0, sum2 = 0, mn = 1e300, mx = -1e300, sj = 1e300;
    long long inv = 0;
    for (int c : members)
    {
      sum += quality.Quality[c];
      sum2 += quality.Quality[c] * quality.Quality[c];
      mn = std::min(mn, quality.Quality[c]);
      mx = std::max(mx, quality.Quality[c]);
      sj = std::min(sj, quality.MinimumScaledJacobian[c]);
      inv += inverted[c];
    }
    const double n = static_cast<double>(members.size());
    EXPECT_EQ(stats.Inverted, inv);
    EXPECT_DOUBLE_EQ(stats.Minimum, mn);
    EXPECT_DOUBLE_EQ(stats.Maximum, mx);
    EXPECT_DOUBLE_EQ(stats.MinimumScaledJacobian, sj);
    EXPECT_NEAR(stats.Mean, sum / n, 1e-15);
    EXPECT_NEAR(
      stats.StandardDeviation, std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))), 1e-12);
  };
  check(quality.PerType[static_cast<int>(ElementType::Tetrahedron)], { 0, 1, 2, 7 });
  check(quality.PerType[static_cast<int>(ElementType::Hexahedron)], { 3, 4 });
  check(quality.PerType[static_cast<int>(ElementType::Wedge)], { 5 });
  check(quality.PerType[static_cast<int>(ElementType::Pyramid)], { 6 });
  check(quality.Overall, { 0, 1, 2, 3, 4, 5, 6, 7 });
  EXPECT_EQ(quality.PerType[static_cast<int>(ElementType::Triangle)].Count, 0);
  EXPECT_EQ(quality.Overall.Inverted, 2);
}

TEST(MeshQuality, MeshPlanarFrameDetectsInvertedSurfaceCells)
{
  // A 3 x 3 grid of unit squares plus two triangles per square of a second grid, rotated into a
  // random plane of 3D space; one quad and one triangle are flipped (reversed node order).
  std::mt19937 rng(32);
  const Eigen::MatrixXd R = RandomRotation(3, rng);
  const Eigen::Vector3d offset(5.0, -2.0, 7.0);
  FlatMesh mesh;
  auto place = [&](double x, double y)
  {
    const Eigen::Vector3d p = R * Eigen::Vector3d(x, y, 0.0) + offset;
    return std::vector<double>{ p[0], p[1], p[2] };
  };
  std::vector<bool> flipped;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      std::vector<std::vector<double>> corners = {
        place(i, j), place(i + 1, j), place(i + 1, j + 1), place(i, j + 1)
      };
      const bool flip = (i == 1 && j == 2);
      if (flip)
      {
        std::swap(corners[1], corners[3]);
      }
      std::vector<double> X;
      for (const auto& c : corners)
      {
        X.insert(X.end(), c.begin(), c.end());
      }
      // Add with 3D coordinates: FlatMesh::Add copies dim = 2 components, so push manually.
      const long long first = static_cast<long long>(mesh.Points.size() / 3);
      mesh.Points.insert(mesh.Points.end(), X.begin(), X.end());
      for (int k = 0; k < 4; ++k)
      {
        mesh.Connectivity.push_back(first + k);
      }
      mesh.Types.push_back(ElementType::Quadrilateral);
      mesh.Offsets.push_back(static_cast<long long>(mesh.Connectivity.size()));
      flipped.push_back(flip);
    }
  }
  // Equilateral triangles of edge 1 beside the grid, the second one flipped.
  for (int t = 0; t < 2; ++t)
  {
    std::vector<std::vector<double>> corners = {
      place(4 + t, 0), place(5 + t, 0), place(4.5 + t, std::sqrt(3.0) / 2)
    };
    if (t == 1)
    {
      std::swap(corners[1], corners[2]);
    }
    const long long first = static_cast<long long>(mesh.Points.size() / 3);
    for (const auto& c : corners)
    {
      mesh.Points.insert(mesh.Points.end(), c.begin(), c.end());
    }
    for (int k = 0; k < 3; ++k)
    {
      mesh.Connectivity.push_back(first + k);
    }
    mesh.Types.push_back(ElementType::Triangle);
    mesh.Offsets.push_back(static_cast<long long>(mesh.Connectivity.size()));
    flipped.push_back(t == 1);
  }

  MeshView view = mesh.View();
  ASSERT_TRUE(ComputeMeshPlanarFrame(view, view.Frame));
  // The majority orientation wins: the frame normal is the plane's +z.
  EXPECT_NEAR(view.Frame.Normal.dot(R.col(2)), 1.0, 1e-12);
  EXPECT_NEAR(view.Frame.U.dot(view.Frame.V), 0.0, 1e-15);
  EXPECT_NEAR(view.Frame.U.cross(view.Frame.V).dot(view.Frame.Normal), 1.0, 1e-15);
  const MeshQuality quality = EvaluateMeshQuality(view);
  for (std::size_t c = 0; c < flipped.size(); ++c)
  {
    EXPECT_EQ(quality.Inverted[c], flipped[c] ? 1 : 0) << "cell " << c;
    if (!flipped[c])
    {
      EXPECT_NEAR(quality.Quality[c], 1.0, 1e-12) << "cell " << c;
    }
  }
  EXPECT_EQ(quality.Overall.Inverted, 2);

  // Why a per-cell normal would be wrong: the flipped quad's own frame makes it look valid.
  MeshView single = view;
  single.Types += 5;
  single.Offsets += 5;
  single.NumberOfCells = 1;
  ASSERT_TRUE(ComputeMeshPlanarFrame(single, single.Frame));
  EXPECT_FALSE(EvaluateMeshQuality(single).Inverted[0]);
}

TEST(MeshQuality, PlanarFrameOfADegenerateSetFails)
{
  FlatMesh mesh;
  mesh.Add(ElementType::Tetrahedron, IdealNodes(ReferenceElement::Get(ElementType::Tetrahedron)));
  MeshView view = mesh.View();
  EXPECT_FALSE(ComputeMeshPlanarFrame(view, view.Frame));
}

// The Inverted array means "not proved valid anywhere in the cell": a hexahedron whose
// determinant is positive at every corner and quadrature point but negative along an edge (see
// TestJacobianValidity.cxx) counts as inverted, with quality 0, next to a valid cube.
TEST(MeshQuality, CellInvertedOnlyBetweenItsSamplesCountsAsInverted)
{
  FlatMesh mesh;
  mesh.Add(ElementType::Hexahedron,
    { -0.276,
      0.352,
      -0.028,
      0.72,
      -0.045,
      0.441,
      1.675,
      1.036,
      0.035,
      -0.381,
      1.252,
      -0.022,
      0.191,
      -0.047,
      1.076,
      1.024,
      0.585,
      0.522,
      0.639,
      0.814,
      1.054,
      -0.068,
      0.877,
      1.279 });
  mesh.Add(ElementType::Hexahedron,
    { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 });
  const MeshQuality quality = EvaluateMeshQuality(mesh.View());
  EXPECT_GT(quality.MinimumDeterminant[0], 0.0); // every sample positive
  EXPECT_EQ(quality.Inverted[0], 1);
  EXPECT_EQ(quality.Quality[0], 0.0);
  EXPECT_EQ(quality.Inverted[1], 0);
  EXPECT_NEAR(quality.Quality[1], 1.0, 1e-12);
  EXPECT_EQ(quality.Overall.Inverted, 1);
}
