// Closed-form models and meshes shared by the high-order tests: the unit cube with projections
// on its planes, and a hollow cylinder (periodic circles and cylinders with seams, trimmed
// annulus planes) with a structured hexahedral mesh classified on it.
#pragma once

#include "TestHierarchicalSmootherGeometry.h"

#include <cmath>

namespace hcs_highorder_test
{
using hcs::ElementType;
using hcs_test::AnalyticModel;
using hcs_test::Vec3;

// Planes of the unit cube model with a closed-form projection (the model has none).
inline AnalyticModel CubeModel()
{
  AnalyticModel model = hcs_test::MakeUnitCubeModel();
  for (int a = 0; a < 3; ++a)
  {
    const int o1 = a == 0 ? 1 : 0;
    const int o2 = a == 2 ? 1 : 2;
    for (int s = 0; s < 2; ++s)
    {
      model.Surfaces[static_cast<std::size_t>(2 * a + s)].Project =
        [o1, o2](const double* p, double& u, double& v)
      {
        u = p[o1];
        v = p[o2];
        return true;
      };
    }
  }
  return model;
}

// ---- a hollow cylinder: 1 <= r <= 2, 0 <= z <= 1, full turn ---------------------------------

constexpr double Inner = 1.0;
constexpr double Outer = 2.0;

inline AnalyticModel HollowCylinderModel()
{
  AnalyticModel model;
  model.Size = std::sqrt(16.0 + 16.0 + 1.0);
  model.Vertices = { { Inner, 0, 0 }, { Outer, 0, 0 }, { Inner, 0, 1 }, { Outer, 0, 1 } };
  // Curves 1-4: circles (inner bottom, outer bottom, inner top, outer top); 5-6: seam lines.
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, Inner));
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, Outer));
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 1 }, Inner));
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 1 }, Outer));
  model.Curves.push_back(hcs_test::MakeLine({ Inner, 0, 0 }, { Inner, 0, 1 }));
  model.Curves.push_back(hcs_test::MakeLine({ Outer, 0, 0 }, { Outer, 0, 1 }));
  // Surfaces 1-2: cylinders (u = angle, v = z); 3-4: annuli at z = 0 and 1, (u, v) = (x, y).
  for (const double r : { Inner, Outer })
  {
    model.Surfaces.push_back(hcs_test::MakeCylinder(r, 0.0, 1.0));
    model.Surfaces.back().Project = [](const double* x, double& u, double& v)
    {
      u = std::atan2(x[1], x[0]);
      u = u < 0 ? u + 2 * M_PI : u;
      v = x[2];
      return true;
    };
  }
  for (const double z : { 0.0, 1.0 })
  {
    model.Surfaces.push_back(
      hcs_test::MakePlane({ 0, 0, z }, { 1, 0, 0 }, { 0, 1, 0 }, -Outer, Outer, -Outer, Outer));
    model.Surfaces.back().Contains = [](double u, double v)
    {
      const double r = std::hypot(u, v);
      return r >= Inner - 1e-12 && r <= Outer + 1e-12;
    };
    model.Surfaces.back().Project = [](const double* x, double& u, double& v)
    {
      u = x[0];
      v = x[1];
      return true;
    };
  }
  return model;
}

// Structured (r, theta, z) hexahedra; theta wraps (node j = NT is node j = 0).
inline hcs::SmoothingMesh HollowCylinderMesh(int NR, int NT, int NZ)
{
  hcs::SmoothingMesh mesh;
  auto id = [&](int i, int j, int k)
  { return (static_cast<long long>(k) * NT + (j % NT)) * (NR + 1) + i; };
  for (int k = 0; k <= NZ; ++k)
    for (int j = 0; j < NT; ++j)
      for (int i = 0; i <= NR; ++i)
      {
        const double r = Inner + (Outer - Inner) * i / NR;
        const double t = 2.0 * M_PI * j / NT;
        const double z = double(k) / NZ;
        const Vec3 p{ r * std::cos(t), r * std::sin(t), z };
        mesh.Points.insert(mesh.Points.end(), p.begin(), p.end());
        const bool wall = i == 0 || i == NR;
        const bool cap = k == 0 || k == NZ;
        const int outer = i == NR ? 1 : 0;
        const int top = k == NZ ? 1 : 0;
        int dimension = 3, tag = 1;
        double a = 0.0, b = 0.0;
        if (wall && cap)
        {
          dimension = j == 0 ? 0 : 1;
          tag = 1 + outer + 2 * top;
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
  mesh.CellOffsets.push_back(0);
  for (int k = 0; k < NZ; ++k)
    for (int j = 0; j < NT; ++j)
      for (int i = 0; i < NR; ++i)
      {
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
        mesh.CellTypes.push_back(ElementType::Hexahedron);
      }
  return mesh;
}

} // namespace hcs_highorder_test
