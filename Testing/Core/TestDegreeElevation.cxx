// Degree elevation onto closed-form models, checked against the models themselves:
// - the unit cube (flat faces, straight edges): node counts of the structured grid, every new
//   node at its straight position and classified on the right entity, qualities unchanged;
// - a hollow cylinder (periodic circles and cylinders with seams, trimmed annulus planes): every
//   curve and surface node exactly on its entity, no node sent across a seam, every element
//   valid, and the volume converging to pi (R^2 - r^2) h with the order;
// - triangles on a sphere through its poles and across its seam: every node on the sphere and
//   next to where it belongs;
// - cap triangles with every corner on a curve (a tip cap at its curve's seam vertex, a thin
//   annulus at the seam): on the cap, not on the surface next to it;
// - the harmonic extension reproduces affine data; bad input is refused with a message.
#include "hcsHighOrderTestModels.h"

#include "hcsDegreeElevation.h"
#include "hcsDistortion.h"
#include "hcsHarmonicExtension.h"
#include "hcsLagrangeBasis.h"
#include "hcsLagrangeTopology.h"
#include "hcsMeshQuality.h"
#include "hcsQuadrature.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

namespace
{
using hcs::ElementType;
using hcs_test::AnalyticModel;
using hcs_test::Vec3;
using namespace hcs_highorder_test;

hcs::MeshView View(const hcs::SmoothingMesh& mesh)
{
  hcs::MeshView view;
  view.Types = mesh.CellTypes.data();
  view.Offsets = mesh.CellOffsets.data();
  view.Connectivity = mesh.CellConnectivity.data();
  view.NumberOfCells = mesh.NumberOfCells();
  view.Points = mesh.Points.data();
  view.NumberOfPoints = mesh.NumberOfNodes();
  return view;
}

double Distance(const double* a, const double* b)
{
  return std::sqrt(
    (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// The position node n interpolates from the input (its straight position).
Vec3 StraightPosition(const hcs::DegreeElevationResult& result,
  const hcs::SmoothingMesh& input,
  long long n)
{
  Vec3 x{ 0, 0, 0 };
  for (long long k = result.SourceOffsets[n]; k < result.SourceOffsets[n + 1]; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      x[c] += result.SourceWeights[k] * input.Points[3 * result.SourceNodes[k] + c];
    }
  }
  return x;
}

// |x_node - entity(parameters)| for a curve or surface node, 0 otherwise.
double ClassificationError(const AnalyticModel& model, const hcs::SmoothingMesh& mesh, long long n)
{
  const double* x = mesh.Points.data() + 3 * n;
  const double* q = mesh.NodeParameters.data() + 2 * n;
  const int tag = mesh.NodeTag[n];
  if (mesh.NodeDimension[n] == 1)
  {
    const Vec3 p = model.CurvePoint(tag, q[0]);
    return Distance(x, p.data());
  }
  if (mesh.NodeDimension[n] == 2)
  {
    const Vec3 p = model.SurfacePoint(tag, q[0], q[1]);
    return Distance(x, p.data());
  }
  return 0.0;
}

TEST(DegreeElevation, StructuredCubeKeepsItsStraightElementsAndClassifiesEveryNode)
{
  const AnalyticModel model = CubeModel();
  for (const bool tetrahedra : { false, true })
  {
    const int n = 3;
    const hcs::SmoothingMesh linear = hcs_test::MakeCubeMesh(n, tetrahedra);
    for (int p = 2; p <= 4; ++p)
    {
      SCOPED_TRACE(
        std::string(tetrahedra ? "tetrahedra" : "hexahedra") + " order " + std::to_string(p));
      hcs::DegreeElevationOptions options;
      options.Order = p;
      const hcs::DegreeElevationResult result = hcs::ElevateDegree(linear, model, options);
      ASSERT_TRUE(result.Message.empty()) << result.Message;
      const hcs::SmoothingMesh& mesh = result.Mesh;
      // Grid counts: vertices, edges, faces, cells of the structured n^3 grid.
      const long long V = (n + 1LL) * (n + 1) * (n + 1);
      if (!tetrahedra)
      {
        const long long E = 3LL * n * (n + 1) * (n + 1);
        const long long F = 3LL * n * n * (n + 1);
        const long long C = 1LL * n * n * n;
        EXPECT_EQ(mesh.NumberOfNodes(),
          V + E * (p - 1) + F * (p - 1) * (p - 1) + C * (p - 1) * (p - 1) * (p - 1));
      }
      // Straight positions everywhere (flat faces), each node on its own entity.
      double worst = 0.0;
      for (long long node = 0; node < mesh.NumberOfNodes(); ++node)
      {
        const Vec3 straight = StraightPosition(result, linear, node);
        worst = std::max(worst, Distance(straight.data(), mesh.Points.data() + 3 * node));
        worst = std::max(worst, ClassificationError(model, mesh, node));
        // Boundary coordinates: how many of x, y, z are 0 or 1 gives the dimension.
        int onBoundary = 0;
        for (int c = 0; c < 3; ++c)
        {
          const double x = mesh.Points[3 * node + c];
          onBoundary += (std::abs(x) < 1e-12 || std::abs(x - 1) < 1e-12) ? 1 : 0;
        }
        EXPECT_EQ(mesh.NodeDimension[node], 3 - onBoundary) << "node " << node;
      }
      EXPECT_LT(worst, 1e-12);
      // Straight elements keep their quality (the affine grid cells of the linear mesh).
      const hcs::MeshQuality before = hcs::EvaluateMeshQuality(View(linear));
      const hcs::MeshQuality after = hcs::EvaluateMeshQuality(View(mesh));
      EXPECT_EQ(after.Overall.Inverted, 0);
      EXPECT_NEAR(after.Overall.Minimum, before.Overall.Minimum, 1e-12);
      EXPECT_NEAR(after.Overall.Mean, before.Overall.Mean, 1e-12);
      // Every new node interpolates the input with weights summing to 1.
      for (long long node = 0; node < mesh.NumberOfNodes(); ++node)
      {
        double sum = 0.0;
        for (long long k = result.SourceOffsets[node]; k < result.SourceOffsets[node + 1]; ++k)
          sum += result.SourceWeights[k];
        ASSERT_NEAR(sum, 1.0, 1e-14);
      }
    }
  }
}

double MeshVolume(const hcs::SmoothingMesh& mesh)
{
  const hcs::MeshView view = View(mesh);
  double volume = 0.0;
  std::vector<double> X(3 * 343);
  for (long long c = 0; c < view.NumberOfCells; ++c)
  {
    hcs::GatherCellCoordinates(view, c, X.data());
    volume += hcs::ElementMeasure(hcs::CellReferenceElement(view, c), X.data());
  }
  return volume;
}

// Area between the circles of radii Outer and Inner, each replaced by its interpolant of order p
// at p + 1 equispaced angles on each of `sectors` arcs: 1/2 closed integral of x dy - y dx.
double InterpolatedAnnulusArea(int sectors, int p)
{
  const hcs::QuadratureRule gauss = hcs::GaussLegendreUnitInterval(20);
  double area = 0.0;
  for (const double radius : { Outer, -Inner })
  {
    const double R = std::abs(radius);
    for (int a = 0; a < sectors; ++a)
    {
      std::vector<double> X(p + 1), Y(p + 1), L(p + 1), dL(p + 1);
      for (int j = 0; j <= p; ++j)
      {
        const double t = 2 * M_PI * (a + double(j) / p) / sectors;
        X[j] = R * std::cos(t);
        Y[j] = R * std::sin(t);
      }
      for (int q = 0; q < gauss.NumberOfPoints(); ++q)
      {
        hcs::LagrangePolynomials1D(p, gauss.Points[q], L.data(), dL.data());
        double x = 0, y = 0, dx = 0, dy = 0;
        for (int j = 0; j <= p; ++j)
        {
          x += L[j] * X[j];
          y += L[j] * Y[j];
          dx += dL[j] * X[j];
          dy += dL[j] * Y[j];
        }
        area += (radius > 0 ? 0.5 : -0.5) * gauss.Weights[q] * (x * dy - y * dx);
      }
    }
  }
  return area;
}

TEST(DegreeElevation, HollowCylinderNodesLieOnTheirEntitiesAcrossTheSeams)
{
  const AnalyticModel model = HollowCylinderModel();
  const hcs::SmoothingMesh linear = HollowCylinderMesh(2, 12, 2);
  const double exact = M_PI * (Outer * Outer - Inner * Inner);
  const double linearError = std::abs(MeshVolume(linear) - exact);
  EXPECT_NEAR(MeshVolume(linear), InterpolatedAnnulusArea(12, 1), 1e-12);
  for (int p = 2; p <= 4; ++p)
  {
    SCOPED_TRACE("order " + std::to_string(p));
    hcs::DegreeElevationOptions options;
    options.Order = p;
    const hcs::DegreeElevationResult result = hcs::ElevateDegree(linear, model, options);
    ASSERT_TRUE(result.Message.empty()) << result.Message;
    const hcs::SmoothingMesh& mesh = result.Mesh;
    const double spacing = 2 * M_PI * Outer / 12 / p;
    long long onWalls = 0;
    for (long long n = linear.NumberOfNodes(); n < mesh.NumberOfNodes(); ++n)
    {
      const double* x = mesh.Points.data() + 3 * n;
      const double r = std::hypot(x[0], x[1]);
      EXPECT_LT(ClassificationError(model, mesh, n), 1e-12) << "node " << n;
      const int dim = mesh.NodeDimension[n];
      const int tag = mesh.NodeTag[n];
      if ((dim == 1 && tag <= 4) || (dim == 2 && tag <= 2))
      {
        // On a circle or a cylinder: exactly at its radius.
        const double radius =
          ((dim == 1 && (tag == 2 || tag == 4)) || (dim == 2 && tag == 2)) ? Outer : Inner;
        EXPECT_NEAR(r, radius, 1e-12) << "node " << n;
        ++onWalls;
      }
      if ((dim == 1 && tag <= 4) || (dim == 2 && tag >= 3))
      {
        EXPECT_TRUE(std::abs(x[2]) < 1e-12 || std::abs(x[2] - 1) < 1e-12) << "node " << n;
      }
      // Next to where the straight element puts it: no node sent around the seam.
      const Vec3 straight = StraightPosition(result, linear, n);
      EXPECT_LT(Distance(straight.data(), x), spacing) << "node " << n;
    }
    EXPECT_GT(onWalls, 0);
    EXPECT_GT(result.NewCurveNodes, 0);
    EXPECT_GT(result.NewSurfaceNodes, 0);
    EXPECT_GT(result.NewInteriorNodes, 0);
    const hcs::MeshQuality quality = hcs::EvaluateMeshQuality(View(mesh));
    EXPECT_EQ(quality.Overall.Inverted, 0);
    // The volume is that of the region between the two circles interpolated at p + 1
    // equispaced angles per sector (shoelace integral of the interpolants, computed here), far
    // closer to the exact annulus than the linear polygon's (4.5 % short with 12 sectors).
    const double volume = MeshVolume(mesh);
    EXPECT_NEAR(volume, InterpolatedAnnulusArea(12, p), 1e-12);
    EXPECT_LT(std::abs(volume - exact), 0.01 * linearError) << "volume " << volume;
  }
}

// ---- a cap whose triangle at the seam vertex has its three corners on the closed curve -------

// A solid cylinder r <= 1, 0 <= z <= 1 whose side is periodic with its seam at angle 0: vertices
// (1, 0, 0) and (1, 0, 1); curves 1-2 the bottom and top circles (closed, seamed at those
// vertices), 3 the seam line; surfaces 1 the side (u = angle, v = z), 2-3 the bottom and top
// discs ((u, v) = (x, y), trimmed to r <= 1).
AnalyticModel SolidCylinderModel()
{
  AnalyticModel model;
  model.Size = 3.0;
  model.Vertices = { { 1, 0, 0 }, { 1, 0, 1 } };
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, 1.0));
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 1 }, 1.0));
  model.Curves.push_back(hcs_test::MakeLine({ 1, 0, 0 }, { 1, 0, 1 }));
  model.Surfaces.push_back(hcs_test::MakeCylinder(1.0, 0.0, 1.0));
  model.Surfaces.back().Project = [](const double* x, double& u, double& v)
  {
    u = std::atan2(x[1], x[0]);
    u = u < 0 ? u + 2 * M_PI : u;
    v = std::min(1.0, std::max(0.0, x[2]));
    return true;
  };
  for (const double z : { 0.0, 1.0 })
  {
    model.Surfaces.push_back(
      hcs_test::MakePlane({ 0, 0, z }, { 1, 0, 0 }, { 0, 1, 0 }, -1.0, 1.0, -1.0, 1.0));
    model.Surfaces.back().Contains = [](double u, double v)
    { return std::hypot(u, v) <= 1 + 1e-12; };
    model.Surfaces.back().Project = [](const double* x, double& u, double& v)
    {
      const double r = std::max(1.0, std::hypot(x[0], x[1]));
      u = x[0] / r;
      v = x[1] / r;
      return true;
    };
  }
  return model;
}

// Two layers of wedges over a cap of 8 circle nodes (angle 2 pi j / 8, j = 0 at the seam), as a
// mesher leaves a cap that is thin next to its seam vertex: the ear (7, 0, 1) at the vertex and
// the triangles (6, 7, 1) and (6, 1, 2), all with their three corners on the circle, and a fan
// from an inside node over the nodes 2 to 6. No cap face around the nodes 7, 0 and 1 has a
// surface node, so the cap is known there only from its faces further along the circle.
hcs::SmoothingMesh SeamEarCylinderMesh()
{
  hcs::SmoothingMesh mesh;
  const int ring = 8;
  auto node = [&](int level, int j) { return static_cast<long long>(level * (ring + 1) + j); };
  for (int level = 0; level < 3; ++level)
  {
    const double z = 0.5 * level;
    const bool cap = level != 1;
    for (int j = 0; j <= ring; ++j)
    {
      const double angle = 2 * M_PI * j / ring;
      const bool middle = j == ring;
      const Vec3 x = middle ? Vec3{ -0.4, 0, z } : Vec3{ std::cos(angle), std::sin(angle), z };
      mesh.Points.insert(mesh.Points.end(), x.begin(), x.end());
      int dimension = 3, tag = 1;
      double a = 0.0, b = 0.0;
      if (middle)
      {
        dimension = cap ? 2 : 3;
        tag = cap ? 2 + level / 2 : 1;
        a = cap ? x[0] : 0.0;
        b = cap ? x[1] : 0.0;
      }
      else if (j == 0)
      {
        dimension = cap ? 0 : 1;
        tag = cap ? 1 + level / 2 : 3;
        a = cap ? 0.0 : z;
      }
      else
      {
        dimension = cap ? 1 : 2;
        tag = cap ? 1 + level / 2 : 1;
        a = angle;
        b = cap ? 0.0 : z;
      }
      mesh.NodeDimension.push_back(dimension);
      mesh.NodeTag.push_back(tag);
      mesh.NodeParameters.insert(mesh.NodeParameters.end(), { a, b });
    }
  }
  // Cap triangles, counter-clockwise seen from +z: three with their corners on the circle, the
  // fan from the off-centre node over the nodes 2 to 6.
  std::vector<std::array<int, 3>> triangles = { { 7, 0, 1 }, { 6, 7, 1 }, { 6, 1, 2 } };
  for (int j = 2; j < 6; ++j)
  {
    triangles.push_back({ ring, j, j + 1 });
  }
  triangles.push_back({ ring, 6, 2 });
  mesh.CellOffsets.push_back(0);
  for (int level = 0; level < 2; ++level)
  {
    for (const auto& t : triangles)
    {
      for (int side = 0; side < 2; ++side)
      {
        for (const int j : t)
        {
          mesh.CellConnectivity.push_back(node(level + side, j));
        }
      }
      mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
      mesh.CellTypes.push_back(ElementType::Wedge);
    }
  }
  return mesh;
}

// The chords (7, 1), (6, 1), (6, 2) cross the cap through its inside: their new nodes and those
// inside the three triangles belong to the cap's disc (straight on the chords: the disc's (u, v)
// is affine), not to the side cylinder, whose parameters between the corners run along the
// circle (the middle node of (7, 1) would land on the seam vertex itself and fold the ear).
TEST(DegreeElevation, CapTriangleWithAllCornersOnTheClosedCurveStaysOnTheCap)
{
  const AnalyticModel model = SolidCylinderModel();
  const hcs::SmoothingMesh linear = SeamEarCylinderMesh();
  ASSERT_EQ(hcs::EvaluateMeshQuality(View(linear)).Overall.Inverted, 0);
  for (long long n = 0; n < linear.NumberOfNodes(); ++n)
  {
    ASSERT_LT(ClassificationError(model, linear, n), 1e-12) << "input node " << n;
  }
  for (int p = 2; p <= 4; ++p)
  {
    SCOPED_TRACE("order " + std::to_string(p));
    hcs::DegreeElevationOptions options;
    options.Order = p;
    const hcs::DegreeElevationResult result = hcs::ElevateDegree(linear, model, options);
    ASSERT_TRUE(result.Message.empty()) << result.Message;
    const hcs::SmoothingMesh& mesh = result.Mesh;
    long long onCapChords = 0;
    for (long long n = linear.NumberOfNodes(); n < mesh.NumberOfNodes(); ++n)
    {
      EXPECT_LT(ClassificationError(model, mesh, n), 1e-12) << "node " << n;
      // The nodes hosted by a chord or inside a triangle of the bottom (nodes 0-8) or the top
      // cap (18-26) whose source vertices are all on the circle: not on a circle edge (two
      // consecutive circle nodes).
      const long long first = result.SourceOffsets[n];
      const long long count = result.SourceOffsets[n + 1] - first;
      const long long level = result.SourceNodes[first] / 9;
      bool onCap = level != 1;
      for (long long k = first; k < first + count; ++k)
      {
        onCap = onCap && result.SourceNodes[k] / 9 == level && result.SourceNodes[k] % 9 != 8;
      }
      const long long gap =
        count == 2 ? std::abs(result.SourceNodes[first] % 9 - result.SourceNodes[first + 1] % 9)
                   : 0;
      if (!onCap || gap == 1 || gap == 7)
      {
        continue;
      }
      ++onCapChords;
      EXPECT_EQ(mesh.NodeDimension[n], 2) << "node " << n;
      EXPECT_EQ(mesh.NodeTag[n], level == 0 ? 2 : 3) << "node " << n;
      const double* x = mesh.Points.data() + 3 * n;
      EXPECT_NEAR(x[2], 0.5 * level, 1e-12) << "node " << n;
      EXPECT_LT(std::hypot(x[0], x[1]), 1.0) << "node " << n;
      if (count == 2)
      {
        // On the chord: the straight position.
        const Vec3 straight = StraightPosition(result, linear, n);
        EXPECT_LT(Distance(straight.data(), x), 1e-12) << "node " << n;
      }
    }
    // Per cap: the three chords' p - 1 nodes, the three triangles' (p - 1)(p - 2) / 2 inside.
    EXPECT_EQ(onCapChords, 2 * 3 * ((p - 1) + (p - 1) * (p - 2) / 2));
    // Valid at p = 2. At the seam vertex the ear's two circle edges leave at nearly 180
    // degrees; with their nodes at equispaced angles, the order-p interpolant of a 45-degree arc
    // leaves its end turned 0.81 degrees inwards at p = 2 but 0.24 and 0.005 degrees outwards
    // at p = 3 and 4, so the ear folds there (theory-high-order.md, section 7).
    if (p == 2)
    {
      EXPECT_EQ(hcs::EvaluateMeshQuality(View(mesh)).Overall.Inverted, 0);
    }
  }
}

// The hollow cylinder one wedge thick: each (r, theta) cell of HollowCylinderMesh(1, NT, NZ)
// split along its diagonal into two wedges, so the caps are annuli one triangle wide whose
// faces have no surface node at all (every corner is on a circle, or a seam vertex), as a
// mesher leaves a thin shell's cut.
hcs::SmoothingMesh ThinHollowCylinderWedges(int NT, int NZ)
{
  hcs::SmoothingMesh mesh = HollowCylinderMesh(1, NT, NZ);
  auto id = [&](int i, int j, int k)
  { return (static_cast<long long>(k) * NT + (j % NT)) * 2 + i; };
  mesh.CellConnectivity.clear();
  mesh.CellOffsets.assign(1, 0);
  mesh.CellTypes.clear();
  for (int k = 0; k < NZ; ++k)
    for (int j = 0; j < NT; ++j)
    {
      // Counter-clockwise seen from +z, bottom triangle then top.
      const std::array<std::array<int, 2>, 3> halves[2] = {
        { { { 0, j }, { 1, j }, { 1, j + 1 } } }, { { { 0, j }, { 1, j + 1 }, { 0, j + 1 } } }
      };
      for (const auto& triangle : halves)
      {
        for (const int level : { k, k + 1 })
          for (const auto& corner : triangle)
            mesh.CellConnectivity.push_back(id(corner[0], corner[1], level));
        mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
        mesh.CellTypes.push_back(ElementType::Wedge);
      }
    }
  return mesh;
}

// A cap triangle at the seam with two corners on the seam vertices (inner and outer circle) and
// one on the outer circle only: the faces along the outer circle that have a surface node are
// all on the outer cylinder, but the triangle lies on the annulus (its plane is the cap's, at
// right angles to the cylinder). Every node between cap corners that is not on a circle edge
// must be on the annulus, at the cap's height, and the elevated mesh valid.
TEST(DegreeElevation, ThinAnnulusCapTrianglesAtTheSeamStayOnTheAnnulus)
{
  const AnalyticModel model = HollowCylinderModel();
  const int NT = 12;
  const hcs::SmoothingMesh linear = ThinHollowCylinderWedges(NT, 2);
  ASSERT_EQ(hcs::EvaluateMeshQuality(View(linear)).Overall.Inverted, 0);
  for (int p = 2; p <= 4; ++p)
  {
    SCOPED_TRACE("order " + std::to_string(p));
    hcs::DegreeElevationOptions options;
    options.Order = p;
    const hcs::DegreeElevationResult result = hcs::ElevateDegree(linear, model, options);
    ASSERT_TRUE(result.Message.empty()) << result.Message;
    const hcs::SmoothingMesh& mesh = result.Mesh;
    long long onAnnulus = 0;
    for (long long n = linear.NumberOfNodes(); n < mesh.NumberOfNodes(); ++n)
    {
      EXPECT_LT(ClassificationError(model, mesh, n), 1e-12) << "node " << n;
      const long long first = result.SourceOffsets[n];
      const long long count = result.SourceOffsets[n + 1] - first;
      const long long level = result.SourceNodes[first] / (2 * NT);
      bool cap = level == 0 || level == 2;
      for (long long k = first; k < first + count; ++k)
      {
        cap = cap && result.SourceNodes[k] / (2 * NT) == level;
      }
      const bool circleEdge =
        count == 2 && result.SourceNodes[first] % 2 == result.SourceNodes[first + 1] % 2;
      if (!cap || circleEdge)
      {
        continue;
      }
      ++onAnnulus;
      EXPECT_EQ(mesh.NodeDimension[n], 2) << "node " << n;
      EXPECT_EQ(mesh.NodeTag[n], level == 0 ? 3 : 4) << "node " << n;
      EXPECT_NEAR(mesh.Points[3 * n + 2], 0.5 * level, 1e-12) << "node " << n;
    }
    // Per cap: NT radial edges, NT diagonals, 2 NT triangles.
    EXPECT_EQ(onAnnulus, 2 * (2 * NT * (p - 1) + 2 * NT * (p - 1) * (p - 2) / 2));
    EXPECT_EQ(hcs::EvaluateMeshQuality(View(mesh)).Overall.Inverted, 0);
  }
}

// ---- triangles on a sphere through both poles and across the seam ----------------------------

TEST(DegreeElevation, SphereTrianglesStayOnTheSphereAtPolesAndSeam)
{
  AnalyticModel model;
  model.Size = 2.0;
  model.Surfaces.push_back(hcs_test::MakeSphere(1.0));
  // A UV sphere: rings of 8 nodes at 3 latitudes, both poles; triangles fan to the poles.
  hcs::SmoothingMesh mesh;
  mesh.Dimension = 2;
  const int ring = 8;
  const double latitudes[3] = { -M_PI / 4, 0.0, M_PI / 4 };
  auto addNode = [&](double u, double v)
  {
    const Vec3 x = model.SurfacePoint(1, u, v);
    mesh.Points.insert(mesh.Points.end(), x.begin(), x.end());
    mesh.NodeDimension.push_back(2);
    mesh.NodeTag.push_back(1);
    mesh.NodeParameters.insert(mesh.NodeParameters.end(), { u, v });
  };
  addNode(0.0, -M_PI / 2); // south pole: node 0
  for (const double v : latitudes)
    for (int j = 0; j < ring; ++j)
      addNode(2 * M_PI * j / ring, v);
  addNode(0.0, M_PI / 2); // north pole: node 1 + 3 ring
  const long long north = 1 + 3 * ring;
  auto node = [&](int layer, int j) { return 1 + layer * ring + (j % ring); };
  mesh.CellOffsets.push_back(0);
  auto triangle = [&](long long a, long long b, long long c)
  {
    mesh.CellConnectivity.insert(mesh.CellConnectivity.end(), { a, b, c });
    mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
    mesh.CellTypes.push_back(ElementType::Triangle);
  };
  for (int j = 0; j < ring; ++j)
  {
    triangle(0, node(0, j + 1), node(0, j));
    for (int layer = 0; layer < 2; ++layer)
    {
      triangle(node(layer, j), node(layer, j + 1), node(layer + 1, j + 1));
      triangle(node(layer, j), node(layer + 1, j + 1), node(layer + 1, j));
    }
    triangle(north, node(2, j), node(2, j + 1));
  }
  for (int p = 2; p <= 4; ++p)
  {
    SCOPED_TRACE("order " + std::to_string(p));
    hcs::DegreeElevationOptions options;
    options.Order = p;
    const hcs::DegreeElevationResult result = hcs::ElevateDegree(mesh, model, options);
    ASSERT_TRUE(result.Message.empty()) << result.Message;
    const double edge = 2 * M_PI / ring;
    for (long long n = mesh.NumberOfNodes(); n < result.Mesh.NumberOfNodes(); ++n)
    {
      const double* x = result.Mesh.Points.data() + 3 * n;
      EXPECT_NEAR(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), 1.0, 1e-12);
      EXPECT_LT(ClassificationError(model, result.Mesh, n), 1e-12);
      const Vec3 straight = StraightPosition(result, mesh, n);
      EXPECT_LT(Distance(straight.data(), x), 0.5 * edge) << "node " << n;
    }
    // On a pole triangle, the nodes along each edge from the pole run along its meridian.
    const hcs::LagrangeTopology& topology = hcs::LagrangeTopology::Get(ElementType::Triangle, p);
    const long long* cell = result.Mesh.CellConnectivity.data() + result.Mesh.CellOffsets[0];
    for (int e = 0; e < topology.NumberOfEdges(); ++e)
    {
      const std::vector<int>& chain = topology.EdgeChain(e);
      if (cell[chain.front()] != 0 && cell[chain.back()] != 0)
        continue; // not an edge from the pole
      const long long other = cell[chain.front()] == 0 ? cell[chain.back()] : cell[chain.front()];
      const double* y = result.Mesh.Points.data() + 3 * other;
      for (std::size_t k = 1; k + 1 < chain.size(); ++k)
      {
        const double* x = result.Mesh.Points.data() + 3 * cell[chain[k]];
        // Same longitude as the edge's other end.
        EXPECT_NEAR(std::atan2(x[1], x[0]), std::atan2(y[1], y[0]), 1e-12);
      }
    }
  }
}

TEST(DegreeElevation, HarmonicExtensionReproducesAffineData)
{
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> coefficient(-2.0, 2.0);
  for (ElementType type : { ElementType::Triangle,
         ElementType::Quadrilateral,
         ElementType::Tetrahedron,
         ElementType::Hexahedron,
         ElementType::Wedge })
  {
    for (int p = 2; p <= 5; ++p)
    {
      const hcs::HarmonicExtension& extension = hcs::HarmonicExtension::Get(type, p);
      const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(type, p);
      const int dim = ref.Dimension();
      double a[4];
      for (double& value : a)
        value = coefficient(rng);
      std::vector<double> values(ref.NumberOfNodes());
      auto affine = [&](int n)
      {
        double f = a[3];
        for (int c = 0; c < dim; ++c)
          f += a[c] * ref.MasterNodes()[n * dim + c];
        return f;
      };
      for (int n = 0; n < ref.NumberOfNodes(); ++n)
        values[n] = extension.InteriorNodes().empty() ? affine(n) : (n % 2 ? 5.0 : -5.0);
      for (const int n : extension.BoundaryNodes())
        values[n] = affine(n);
      extension.Extend(values.data(), 1);
      for (int n = 0; n < ref.NumberOfNodes(); ++n)
        EXPECT_NEAR(values[n], affine(n), 1e-12) << hcs::ElementTypeName(type) << " " << p;
      EXPECT_EQ(extension.BoundaryNodes().size() + extension.InteriorNodes().size(),
        static_cast<std::size_t>(ref.NumberOfNodes()));
    }
  }
}

TEST(DegreeElevation, RefusesPyramidsHighOrderInputAndBadOrders)
{
  const AnalyticModel model = CubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(1);
  hcs::DegreeElevationOptions options;
  options.Order = 1;
  EXPECT_NE(hcs::ElevateDegree(mesh, model, options).Message.find("order"), std::string::npos);
  options.Order = hcs::MaximumLagrangeOrder + 1;
  EXPECT_NE(hcs::ElevateDegree(mesh, model, options).Message.find("order"), std::string::npos);
  options.Order = 2;
  const hcs::DegreeElevationResult twice =
    hcs::ElevateDegree(hcs::ElevateDegree(mesh, model, options).Mesh, model, options);
  EXPECT_NE(twice.Message.find("not linear"), std::string::npos) << twice.Message;
  // A pyramid: the cube's 8 nodes reused as a (degenerate) pyramid's 5.
  mesh.CellTypes[0] = ElementType::Pyramid;
  mesh.CellConnectivity.resize(5);
  mesh.CellOffsets = { 0, 5 };
  EXPECT_NE(hcs::ElevateDegree(mesh, model, options).Message.find("pyramid"), std::string::npos);
}

} // namespace
