// Algorithm 1 on curved, periodic and trimmed entities: a structured hexahedral mesh of a thick
// hollow cylinder (1 <= r <= 2, 0 <= z <= 1, full turn). The model has OCCT's topology for such a
// solid: four periodic circle edges, two seam lines, two cylindrical faces with a periodic u seam
// and two planar annulus faces (trimmed planes: the parameter rectangle contains points outside
// the face). Every non-vertex node is randomised on its entity, the mesh gets tangled, and the
// smoother must untangle it with every node exactly on its entity.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace
{

using hcs_test::AnalyticModel;
using hcs_test::Vec3;

constexpr double Inner = 1.0;
constexpr double Outer = 2.0;

AnalyticModel HollowCylinderModel()
{
  AnalyticModel model;
  model.Size = std::sqrt(16.0 + 16.0 + 1.0);
  model.Vertices = { { Inner, 0, 0 }, { Outer, 0, 0 }, { Inner, 0, 1 }, { Outer, 0, 1 } };
  // Edges 1-4: circles (inner bottom, outer bottom, inner top, outer top); 5-6: seams.
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, Inner));
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, Outer));
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 1 }, Inner));
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 1 }, Outer));
  model.Curves.push_back(hcs_test::MakeLine({ Inner, 0, 0 }, { Inner, 0, 1 }));
  model.Curves.push_back(hcs_test::MakeLine({ Outer, 0, 0 }, { Outer, 0, 1 }));
  // Faces 1-2: cylinders (u = angle, v = z); 3-4: annuli at z = 0 and z = 1, (u, v) = (x, y).
  model.Surfaces.push_back(hcs_test::MakeCylinder(Inner, 0.0, 1.0));
  model.Surfaces.push_back(hcs_test::MakeCylinder(Outer, 0.0, 1.0));
  for (const double z : { 0.0, 1.0 })
  {
    model.Surfaces.push_back(
      hcs_test::MakePlane({ 0, 0, z }, { 1, 0, 0 }, { 0, 1, 0 }, -Outer, Outer, -Outer, Outer));
    model.Surfaces.back().Contains = [](double u, double v)
    {
      const double r = std::hypot(u, v);
      return r >= Inner && r <= Outer;
    };
  }
  return model;
}

struct CylinderGrid
{
  int NR = 3;
  int NT = 24;
  int NZ = 3;
};

// Structured mesh in (r, theta, z); theta wraps, so node j = NT is node j = 0.
hcs::SmoothingMesh HollowCylinderMesh(const CylinderGrid& g)
{
  hcs::SmoothingMesh mesh;
  auto id = [&](int i, int j, int k)
  { return (static_cast<long long>(k) * g.NT + (j % g.NT)) * (g.NR + 1) + i; };
  for (int k = 0; k <= g.NZ; ++k)
  {
    for (int j = 0; j < g.NT; ++j)
    {
      for (int i = 0; i <= g.NR; ++i)
      {
        const double r = Inner + (Outer - Inner) * i / g.NR;
        const double t = 2.0 * M_PI * j / g.NT;
        const double z = double(k) / g.NZ;
        const Vec3 p{ r * std::cos(t), r * std::sin(t), z };
        mesh.Points.insert(mesh.Points.end(), p.begin(), p.end());
        const bool wall = i == 0 || i == g.NR;
        const bool cap = k == 0 || k == g.NZ;
        const int outer = i == g.NR ? 1 : 0;
        const int top = k == g.NZ ? 1 : 0;
        int dimension = 3;
        int tag = 1;
        double a = 0.0;
        double b = 0.0;
        if (wall && cap)
        {
          dimension = j == 0 ? 0 : 1;
          tag = 1 + outer + 2 * top; // vertex and circle numbering coincide
          a = j == 0 ? 0.0 : t;
        }
        else if (wall)
        {
          dimension = j == 0 ? 1 : 2;
          tag = j == 0 ? 5 + outer : 1 + outer;
          a = j == 0 ? z : t;
          b = j == 0 ? 0.0 : z;
        }
        else if (cap)
        {
          dimension = 2;
          tag = 3 + top;
          a = p[0];
          b = p[1];
        }
        mesh.NodeDimension.push_back(dimension);
        mesh.NodeTag.push_back(tag);
        mesh.NodeParameters.insert(mesh.NodeParameters.end(), { a, b });
      }
    }
  }
  mesh.CellOffsets.push_back(0);
  for (int k = 0; k < g.NZ; ++k)
  {
    for (int j = 0; j < g.NT; ++j)
    {
      for (int i = 0; i < g.NR; ++i)
      {
        // (r, theta, z) is right-handed: VTK's positive hexahedron.
        mesh.CellConnectivity.insert(mesh.CellConnectivity.end(),
          { id(i, j, k),
            id(i + 1, j, k),
            id(i + 1, j + 1, k),
            id(i, j + 1, k),
            id(i, j, k + 1),
            id(i + 1, j, k + 1),
            id(i + 1, j + 1, k + 1),
            id(i, j + 1, k + 1) });
        mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
        mesh.CellTypes.push_back(hcs::ElementType::Hexahedron);
      }
    }
  }
  return mesh;
}

// Moves every non-vertex node on its entity by up to `amplitude` grid spacings (interior nodes
// by `interior` spacings in r, theta and z).
void Randomize(hcs::SmoothingMesh& mesh,
  const AnalyticModel& model,
  const CylinderGrid& g,
  double amplitude,
  double interior,
  unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double dt = 2.0 * M_PI / g.NT;
  const double dz = 1.0 / g.NZ;
  const double dr = (Outer - Inner) / g.NR;
  auto wrap = [](double t) { return t < 0 ? t + 2 * M_PI : (t >= 2 * M_PI ? t - 2 * M_PI : t); };
  auto clamp = [](double x, double lo, double hi) { return std::min(hi, std::max(lo, x)); };
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    double* p = mesh.Points.data() + 3 * n;
    double* q = mesh.NodeParameters.data() + 2 * n;
    const int tag = mesh.NodeTag[i];
    Vec3 x{ p[0], p[1], p[2] };
    if (mesh.NodeDimension[i] == 1 && tag <= 4)
    {
      q[0] = wrap(q[0] + amplitude * dt * unit(random));
      x = model.CurvePoint(tag, q[0]);
    }
    else if (mesh.NodeDimension[i] == 1)
    {
      q[0] = clamp(q[0] + amplitude * dz * unit(random), 0.05, 0.95);
      x = model.CurvePoint(tag, q[0]);
    }
    else if (mesh.NodeDimension[i] == 2 && tag <= 2)
    {
      q[0] = wrap(q[0] + amplitude * dt * unit(random));
      q[1] = clamp(q[1] + amplitude * dz * unit(random), 0.05, 0.95);
      x = model.SurfacePoint(tag, q[0], q[1]);
    }
    else if (mesh.NodeDimension[i] == 2)
    {
      const double r =
        clamp(std::hypot(q[0], q[1]) + amplitude * dr * unit(random), Inner + 0.05, Outer - 0.05);
      const double t = std::atan2(q[1], q[0]) + amplitude * dt * unit(random);
      q[0] = r * std::cos(t);
      q[1] = r * std::sin(t);
      x = model.SurfacePoint(tag, q[0], q[1]);
    }
    else if (mesh.NodeDimension[i] == 3)
    {
      const double r = std::hypot(p[0], p[1]) + interior * dr * unit(random);
      const double t = std::atan2(p[1], p[0]) + interior * dt * unit(random);
      x = { r * std::cos(t), r * std::sin(t), p[2] + interior * dz * unit(random) };
    }
    std::copy(x.begin(), x.end(), p);
  }
}

TEST(HierarchicalSmootherCylinder, TangledHollowCylinderIsUntangledOnItsEntities)
{
  const AnalyticModel model = HollowCylinderModel();
  const CylinderGrid grid;
  hcs::SmoothingMesh mesh = HollowCylinderMesh(grid);
  hcs::SmoothingMesh structured = mesh;
  hcs::SmootherOptions measureOnly;
  measureOnly.MaximumSweeps = 0;
  const hcs::SmootherResult original =
    hcs::HierarchicalSmoother(&model, measureOnly).Run(structured);
  ASSERT_TRUE(original.History.size() == 1u && original.History[0].InvertedCount == 0);

  Randomize(mesh, model, grid, 0.45, 1.0, 3);
  const hcs::SmoothingMesh input = mesh;
  const hcs::SmootherResult result =
    hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  ASSERT_TRUE(result.Message.empty()) << result.Message;
  ASSERT_GT(result.History.front().InvertedCount, 20);
  EXPECT_TRUE(result.Converged);
  EXPECT_EQ(result.History.back().InvertedCount, 0);
  // The structured mesh is not optimal (its cells are curved wedges of different sizes), so
  // compare with it: the smoothed mesh must be about as good on average.
  EXPECT_GT(result.History.back().MeanQuality, 0.98 * original.History[0].MeanQuality);
  EXPECT_GT(result.History.back().MinimumQuality, 0.5 * original.History[0].MinimumQuality);

  // Every node exactly on its entity, parameters in range, vertices bit-for-bit.
  long long crossedSeam = 0;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    const double* p = mesh.Points.data() + 3 * n;
    const double* q = mesh.NodeParameters.data() + 2 * n;
    const int tag = mesh.NodeTag[i];
    switch (mesh.NodeDimension[i])
    {
      case 0:
        ASSERT_EQ(std::memcmp(p, input.Points.data() + 3 * n, 3 * sizeof(double)), 0);
        break;
      case 1:
      {
        const Vec3 x = model.CurvePoint(tag, q[0]);
        ASSERT_EQ(std::memcmp(x.data(), p, sizeof(x)), 0) << "node " << n;
        const hcs::ParameterRange range = model.CurveRange(tag);
        ASSERT_GE(q[0], range.Min);
        ASSERT_LE(q[0], range.Max);
        break;
      }
      case 2:
      {
        const Vec3 x = model.SurfacePoint(tag, q[0], q[1]);
        ASSERT_EQ(std::memcmp(x.data(), p, sizeof(x)), 0) << "node " << n;
        ASSERT_TRUE(model.SurfaceContains(tag, q[0], q[1])) << "node " << n;
        if (tag <= 2)
        {
          ASSERT_GE(q[0], 0.0);
          ASSERT_LT(q[0], 2 * M_PI);
          const double before = input.NodeParameters[2 * i];
          crossedSeam += std::abs(q[0] - before) > M_PI ? 1 : 0;
        }
        break;
      }
      default:
        break;
    }
  }
  std::cout << "sweeps " << result.History.size() - 1 << ", inverted "
            << result.History.front().InvertedCount << " -> " << result.History.back().InvertedCount
            << ", quality min/mean " << result.History.back().MinimumQuality << " / "
            << result.History.back().MeanQuality << " (structured "
            << original.History[0].MinimumQuality << " / " << original.History[0].MeanQuality
            << "), cylinder-face nodes that crossed the seam: " << crossedSeam << "\n";
}

} // namespace
