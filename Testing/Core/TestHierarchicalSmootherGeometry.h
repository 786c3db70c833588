// Closed-form geometry models and structured meshes for the node-solver and smoother tests
// (and the benchmark): lines, circles, planes, a cylinder with a periodic u seam, a sphere with
// poles, the unit square (4 vertices, 4 edges, 1 face) and the unit cube (8, 12, 6).
//
// Every parameterization is written out with its exact first and second derivatives, so the
// tests compare the smoother's chain rule against finite differences of an independent formula.
#pragma once

#include "hcsGeometryModel.h"
#include "hcsSmoothingMesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace hcs_test
{

using Vec3 = std::array<double, 3>;

struct AnalyticCurve
{
  hcs::ParameterRange Range;
  // (t, p, d1, d2): all three outputs non-null.
  std::function<void(double, double*, double*, double*)> Evaluate;
};

struct AnalyticSurface
{
  hcs::ParameterRange U;
  hcs::ParameterRange V;
  // (u, v, p, du, dv, duu, duv, dvv): all outputs non-null.
  std::function<void(double, double, double*, double*, double*, double*, double*, double*)>
    Evaluate;
  // Trimming: true inside the face. Defaults to the parameter rectangle.
  std::function<bool(double, double)> Contains;
  // Closed-form nearest parameters (optional; without it ProjectOnSurface fails).
  std::function<bool(const double*, double&, double&)> Project;
};

class AnalyticModel : public hcs::GeometryModel
{
public:
  std::vector<Vec3> Vertices;
  std::vector<AnalyticCurve> Curves;
  std::vector<AnalyticSurface> Surfaces;
  double Size = 1.0;

  int NumberOfEntities(int dim) const override
  {
    switch (dim)
    {
      case 0:
        return static_cast<int>(Vertices.size());
      case 1:
        return static_cast<int>(Curves.size());
      case 2:
        return static_cast<int>(Surfaces.size());
      default:
        return 0;
    }
  }
  double ModelSize() const override { return Size; }
  void VertexPoint(int tag, double p[3]) const override
  {
    for (int k = 0; k < 3; ++k)
    {
      p[k] = Vertices[static_cast<std::size_t>(tag - 1)][static_cast<std::size_t>(k)];
    }
  }
  hcs::ParameterRange CurveRange(int tag) const override { return Curve(tag).Range; }
  void CurveD2(int tag, double t, double p[3], double d1[3], double d2[3]) const override
  {
    double a[3];
    double b[3];
    double c[3];
    Curve(tag).Evaluate(t, a, b, c);
    Copy(a, p);
    Copy(b, d1);
    Copy(c, d2);
  }
  hcs::ParameterRange SurfaceURange(int tag) const override { return Surface(tag).U; }
  hcs::ParameterRange SurfaceVRange(int tag) const override { return Surface(tag).V; }
  void SurfaceD2(int tag,
    double u,
    double v,
    double p[3],
    double du[3],
    double dv[3],
    double duu[3],
    double duv[3],
    double dvv[3]) const override
  {
    double o[6][3];
    Surface(tag).Evaluate(u, v, o[0], o[1], o[2], o[3], o[4], o[5]);
    Copy(o[0], p);
    Copy(o[1], du);
    Copy(o[2], dv);
    Copy(o[3], duu);
    Copy(o[4], duv);
    Copy(o[5], dvv);
  }
  bool SurfaceContains(int tag, double u, double v) const override
  {
    const AnalyticSurface& s = Surface(tag);
    if (s.Contains)
    {
      return s.Contains(u, v);
    }
    const bool inU = s.U.Periodic || (u >= s.U.Min && u <= s.U.Max);
    const bool inV = s.V.Periodic || (v >= s.V.Min && v <= s.V.Max);
    return inU && inV;
  }
  // The smoother works in parameters; it projects only to step across poles of a surface.
  bool ProjectOnCurve(int, const double*, double&, double&) const override { return false; }
  bool ProjectOnSurface(int tag, const double* p, double& u, double& v, double& d) const override
  {
    const AnalyticSurface& s = Surface(tag);
    if (!s.Project || !s.Project(p, u, v))
    {
      return false;
    }
    const Vec3 x = SurfacePoint(tag, u, v);
    d = std::sqrt((x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) +
                  (x[2] - p[2]) * (x[2] - p[2]));
    return true;
  }
  /// Closed forms have no mutable state: a copy serves another thread. Only when
  /// ThreadSafeClones is set, so the default tests also cover the serial fallback.
  std::unique_ptr<hcs::GeometryModel> CloneForThread() const override
  {
    return ThreadSafeClones ? std::make_unique<AnalyticModel>(*this) : nullptr;
  }
  bool ThreadSafeClones = false;

  Vec3 CurvePoint(int tag, double t) const
  {
    Vec3 p;
    CurveD2(tag, t, p.data(), nullptr, nullptr);
    return p;
  }
  Vec3 SurfacePoint(int tag, double u, double v) const
  {
    Vec3 p;
    SurfaceD2(tag, u, v, p.data(), nullptr, nullptr, nullptr, nullptr, nullptr);
    return p;
  }

private:
  static void Copy(const double* from, double* to)
  {
    if (to != nullptr)
    {
      to[0] = from[0];
      to[1] = from[1];
      to[2] = from[2];
    }
  }
  const AnalyticCurve& Curve(int tag) const { return Curves[static_cast<std::size_t>(tag - 1)]; }
  const AnalyticSurface& Surface(int tag) const
  {
    return Surfaces[static_cast<std::size_t>(tag - 1)];
  }
};

// ---- parameterizations ---------------------------------------------------------------------

inline AnalyticCurve MakeLine(Vec3 a, Vec3 b)
{
  AnalyticCurve c;
  c.Range = { 0.0, 1.0, false };
  c.Evaluate = [a, b](double t, double* p, double* d1, double* d2)
  {
    for (int k = 0; k < 3; ++k)
    {
      p[k] = a[k] + t * (b[k] - a[k]);
      d1[k] = b[k] - a[k];
      d2[k] = 0.0;
    }
  };
  return c;
}

/// Circle of radius r around `center` in the plane z = center z, t in [0, 2 pi) periodic.
inline AnalyticCurve MakeCircle(Vec3 center, double r)
{
  AnalyticCurve c;
  c.Range = { 0.0, 2.0 * M_PI, true };
  c.Evaluate = [center, r](double t, double* p, double* d1, double* d2)
  {
    const double ct = std::cos(t);
    const double st = std::sin(t);
    p[0] = center[0] + r * ct;
    p[1] = center[1] + r * st;
    p[2] = center[2];
    d1[0] = -r * st;
    d1[1] = r * ct;
    d1[2] = 0.0;
    d2[0] = -r * ct;
    d2[1] = -r * st;
    d2[2] = 0.0;
  };
  return c;
}

/// Circle center + r (cos t e1 + sin t e2) for orthonormal e1, e2; t in [0, 2 pi) periodic.
inline AnalyticCurve MakeCircleInPlane(Vec3 center, Vec3 e1, Vec3 e2, double r)
{
  AnalyticCurve c;
  c.Range = { 0.0, 2.0 * M_PI, true };
  c.Evaluate = [center, e1, e2, r](double t, double* p, double* d1, double* d2)
  {
    const double ct = std::cos(t);
    const double st = std::sin(t);
    for (int k = 0; k < 3; ++k)
    {
      p[k] = center[k] + r * (ct * e1[k] + st * e2[k]);
      d1[k] = r * (-st * e1[k] + ct * e2[k]);
      d2[k] = -r * (ct * e1[k] + st * e2[k]);
    }
  };
  return c;
}

/// Plane origin + u e1 + v e2 over [u0,u1] x [v0,v1].
inline AnalyticSurface
MakePlane(Vec3 origin, Vec3 e1, Vec3 e2, double u0, double u1, double v0, double v1)
{
  AnalyticSurface s;
  s.U = { u0, u1, false };
  s.V = { v0, v1, false };
  s.Evaluate =
    [origin, e1, e2](
      double u, double v, double* p, double* du, double* dv, double* duu, double* duv, double* dvv)
  {
    for (int k = 0; k < 3; ++k)
    {
      p[k] = origin[k] + u * e1[k] + v * e2[k];
      du[k] = e1[k];
      dv[k] = e2[k];
      duu[k] = duv[k] = dvv[k] = 0.0;
    }
  };
  return s;
}

/// Cylinder (r cos u, r sin u, v): u in [0, 2 pi) periodic (seam at u = 0), v in [v0, v1].
inline AnalyticSurface MakeCylinder(double r, double v0, double v1)
{
  AnalyticSurface s;
  s.U = { 0.0, 2.0 * M_PI, true };
  s.V = { v0, v1, false };
  s.Evaluate =
    [r](
      double u, double v, double* p, double* du, double* dv, double* duu, double* duv, double* dvv)
  {
    const double cu = std::cos(u);
    const double su = std::sin(u);
    p[0] = r * cu;
    p[1] = r * su;
    p[2] = v;
    du[0] = -r * su;
    du[1] = r * cu;
    du[2] = 0.0;
    dv[0] = dv[1] = 0.0;
    dv[2] = 1.0;
    duu[0] = -r * cu;
    duu[1] = -r * su;
    duu[2] = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      duv[k] = dvv[k] = 0.0;
    }
  };
  return s;
}

/// Sphere (r cos v cos u, r cos v sin u, r sin v): u in [0, 2 pi) periodic, v in
/// [-pi/2, pi/2] with poles at v = +-pi/2 (phi_u = 0 there).
inline AnalyticSurface MakeSphere(double r)
{
  AnalyticSurface s;
  s.U = { 0.0, 2.0 * M_PI, true };
  s.V = { -0.5 * M_PI, 0.5 * M_PI, false };
  s.Evaluate =
    [r](
      double u, double v, double* p, double* du, double* dv, double* duu, double* duv, double* dvv)
  {
    const double cu = std::cos(u);
    const double su = std::sin(u);
    const double cv = std::cos(v);
    const double sv = std::sin(v);
    p[0] = r * cv * cu;
    p[1] = r * cv * su;
    p[2] = r * sv;
    du[0] = -r * cv * su;
    du[1] = r * cv * cu;
    du[2] = 0.0;
    dv[0] = -r * sv * cu;
    dv[1] = -r * sv * su;
    dv[2] = r * cv;
    duu[0] = -r * cv * cu;
    duu[1] = -r * cv * su;
    duu[2] = 0.0;
    duv[0] = r * sv * su;
    duv[1] = -r * sv * cu;
    duv[2] = 0.0;
    dvv[0] = -r * cv * cu;
    dvv[1] = -r * cv * su;
    dvv[2] = -r * sv;
  };
  s.Project = [](const double* p, double& u, double& v)
  {
    const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
    u = std::atan2(p[1], p[0]);
    u = u < 0.0 ? u + 2.0 * M_PI : u;
    v = std::atan2(p[2], rho);
    return rho > 0.0 || p[2] != 0.0;
  };
  return s;
}

// ---- the unit square and the unit cube -----------------------------------------------------

/// Unit square [0,1]^2 in z = 0. Vertex tag 1 + i + 2 j for the corner (i, j) in {0,1}^2.
/// Edge tag 1 + 2 a + s: the edge along axis a (0 = x, 1 = y) with the other coordinate s,
/// parameter t = the coordinate along a. Face 1: (u, v) = (x, y).
inline AnalyticModel MakeUnitSquareModel()
{
  AnalyticModel model;
  model.Size = std::sqrt(2.0);
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      model.Vertices.push_back({ double(i), double(j), 0.0 });
    }
  }
  for (int a = 0; a < 2; ++a)
  {
    for (int s = 0; s < 2; ++s)
    {
      Vec3 start{ 0, 0, 0 };
      start[static_cast<std::size_t>(1 - a)] = s;
      Vec3 end = start;
      end[static_cast<std::size_t>(a)] = 1.0;
      model.Curves.push_back(MakeLine(start, end));
    }
  }
  model.Surfaces.push_back(MakePlane({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, 0, 1, 0, 1));
  return model;
}

/// Unit cube [0,1]^3. Vertex tag 1 + i + 2 j + 4 k. Edge tag 1 + 4 a + b1 + 2 b2: along axis a,
/// the other two axes (increasing) fixed at b1, b2; t = the coordinate along a. Face tag
/// 1 + 2 a + s: axis a fixed at s; (u, v) = the other two coordinates (increasing axes).
inline AnalyticModel MakeUnitCubeModel()
{
  AnalyticModel model;
  model.Size = std::sqrt(3.0);
  for (int k = 0; k < 2; ++k)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int i = 0; i < 2; ++i)
      {
        model.Vertices.push_back({ double(i), double(j), double(k) });
      }
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    const int o1 = a == 0 ? 1 : 0;
    const int o2 = a == 2 ? 1 : 2;
    for (int b2 = 0; b2 < 2; ++b2)
    {
      for (int b1 = 0; b1 < 2; ++b1)
      {
        Vec3 start{ 0, 0, 0 };
        start[static_cast<std::size_t>(o1)] = b1;
        start[static_cast<std::size_t>(o2)] = b2;
        Vec3 end = start;
        end[static_cast<std::size_t>(a)] = 1.0;
        model.Curves.push_back(MakeLine(start, end));
      }
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    const int o1 = a == 0 ? 1 : 0;
    const int o2 = a == 2 ? 1 : 2;
    for (int s = 0; s < 2; ++s)
    {
      Vec3 origin{ 0, 0, 0 };
      origin[static_cast<std::size_t>(a)] = s;
      Vec3 e1{ 0, 0, 0 };
      Vec3 e2{ 0, 0, 0 };
      e1[static_cast<std::size_t>(o1)] = 1.0;
      e2[static_cast<std::size_t>(o2)] = 1.0;
      model.Surfaces.push_back(MakePlane(origin, e1, e2, 0, 1, 0, 1));
    }
  }
  return model;
}

/// Structured n x n quadrilateral mesh of the unit square, classified on MakeUnitSquareModel.
inline hcs::SmoothingMesh MakeSquareQuadMesh(int n)
{
  hcs::SmoothingMesh mesh;
  mesh.Dimension = 2;
  auto id = [n](int i, int j) { return static_cast<long long>(j) * (n + 1) + i; };
  for (int j = 0; j <= n; ++j)
  {
    for (int i = 0; i <= n; ++i)
    {
      const double x = double(i) / n;
      const double y = double(j) / n;
      mesh.Points.insert(mesh.Points.end(), { x, y, 0.0 });
      const bool bi = i == 0 || i == n;
      const bool bj = j == 0 || j == n;
      if (bi && bj)
      {
        mesh.NodeDimension.push_back(0);
        mesh.NodeTag.push_back(1 + (i == n) + 2 * (j == n));
        mesh.NodeParameters.insert(mesh.NodeParameters.end(), { 0.0, 0.0 });
      }
      else if (bi || bj)
      {
        const int a = bj ? 0 : 1; // free axis
        const int s = bj ? (j == n) : (i == n);
        mesh.NodeDimension.push_back(1);
        mesh.NodeTag.push_back(1 + 2 * a + s);
        mesh.NodeParameters.insert(mesh.NodeParameters.end(), { a == 0 ? x : y, 0.0 });
      }
      else
      {
        mesh.NodeDimension.push_back(2);
        mesh.NodeTag.push_back(1);
        mesh.NodeParameters.insert(mesh.NodeParameters.end(), { x, y });
      }
    }
  }
  mesh.CellOffsets.push_back(0);
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      mesh.CellConnectivity.insert(
        mesh.CellConnectivity.end(), { id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) });
      mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
      mesh.CellTypes.push_back(hcs::ElementType::Quadrilateral);
    }
  }
  return mesh;
}

/// Structured n^3 mesh of the unit cube, classified on MakeUnitCubeModel: hexahedra, or each
/// hexahedron split into 6 tetrahedra around its main diagonal when `tetrahedra`.
inline hcs::SmoothingMesh MakeCubeMesh(int n, bool tetrahedra = false)
{
  hcs::SmoothingMesh mesh;
  mesh.Dimension = 3;
  auto id = [n](int i, int j, int k)
  { return (static_cast<long long>(k) * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
  {
    for (int j = 0; j <= n; ++j)
    {
      for (int i = 0; i <= n; ++i)
      {
        const int c[3] = { i, j, k };
        const double x[3] = { double(i) / n, double(j) / n, double(k) / n };
        mesh.Points.insert(mesh.Points.end(), { x[0], x[1], x[2] });
        int boundary = 0;
        for (int a = 0; a < 3; ++a)
        {
          boundary += (c[a] == 0 || c[a] == n) ? 1 : 0;
        }
        if (boundary == 3)
        {
          mesh.NodeDimension.push_back(0);
          mesh.NodeTag.push_back(1 + (i == n) + 2 * (j == n) + 4 * (k == n));
          mesh.NodeParameters.insert(mesh.NodeParameters.end(), { 0.0, 0.0 });
        }
        else if (boundary == 2)
        {
          int a = 0;
          while (c[a] == 0 || c[a] == n)
          {
            ++a;
          }
          const int o1 = a == 0 ? 1 : 0;
          const int o2 = a == 2 ? 1 : 2;
          mesh.NodeDimension.push_back(1);
          mesh.NodeTag.push_back(1 + 4 * a + (c[o1] == n) + 2 * (c[o2] == n));
          mesh.NodeParameters.insert(mesh.NodeParameters.end(), { x[a], 0.0 });
        }
        else if (boundary == 1)
        {
          int a = 0;
          while (c[a] != 0 && c[a] != n)
          {
            ++a;
          }
          const int o1 = a == 0 ? 1 : 0;
          const int o2 = a == 2 ? 1 : 2;
          mesh.NodeDimension.push_back(2);
          mesh.NodeTag.push_back(1 + 2 * a + (c[a] == n));
          mesh.NodeParameters.insert(mesh.NodeParameters.end(), { x[o1], x[o2] });
        }
        else
        {
          mesh.NodeDimension.push_back(3);
          mesh.NodeTag.push_back(1);
          mesh.NodeParameters.insert(mesh.NodeParameters.end(), { 0.0, 0.0 });
        }
      }
    }
  }
  mesh.CellOffsets.push_back(0);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const long long h[8] = { id(i, j, k),
          id(i + 1, j, k),
          id(i + 1, j + 1, k),
          id(i, j + 1, k),
          id(i, j, k + 1),
          id(i + 1, j, k + 1),
          id(i + 1, j + 1, k + 1),
          id(i, j + 1, k + 1) };
        if (!tetrahedra)
        {
          mesh.CellConnectivity.insert(mesh.CellConnectivity.end(), h, h + 8);
          mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
          mesh.CellTypes.push_back(hcs::ElementType::Hexahedron);
          continue;
        }
        // Six positive tetrahedra sharing the diagonal 0-6 (Kuhn subdivision).
        const int tets[6][4] = { { 0, 1, 2, 6 },
          { 0, 2, 3, 6 },
          { 0, 3, 7, 6 },
          { 0, 7, 4, 6 },
          { 0, 4, 5, 6 },
          { 0, 5, 1, 6 } };
        for (const auto& t : tets)
        {
          mesh.CellConnectivity.insert(
            mesh.CellConnectivity.end(), { h[t[0]], h[t[1]], h[t[2]], h[t[3]] });
          mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
          mesh.CellTypes.push_back(hcs::ElementType::Tetrahedron);
        }
      }
    }
  }
  return mesh;
}

/// Moves every node that is not on a CAD vertex randomly ON ITS ENTITY: curve nodes by up to
/// `curveAmplitude` grid spacings along the edge, surface nodes by up to `surfaceAmplitude` in
/// each parameter, interior nodes by up to `interiorAmplitude` in each coordinate. Parameters are
/// clamped into [0.01, 0.99] so boundary nodes stay on their (unit-length) line or plane face.
inline void RandomizeOnEntities(hcs::SmoothingMesh& mesh,
  const AnalyticModel& model,
  double spacing,
  double curveAmplitude,
  double surfaceAmplitude,
  double interiorAmplitude,
  unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto clamp = [](double t) { return std::min(0.99, std::max(0.01, t)); };
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    double* p = mesh.Points.data() + 3 * n;
    double* q = mesh.NodeParameters.data() + 2 * n;
    const int tag = mesh.NodeTag[i];
    switch (mesh.NodeDimension[i])
    {
      case 1:
      {
        q[0] = clamp(q[0] + curveAmplitude * spacing * unit(random));
        const Vec3 x = model.CurvePoint(tag, q[0]);
        std::copy(x.begin(), x.end(), p);
        break;
      }
      case 2:
      {
        if (mesh.Dimension == 2 && interiorAmplitude > 0.0)
        {
          // Interior of a planar mesh: move like an interior node, then reparameterize.
          q[0] = clamp(q[0] + interiorAmplitude * spacing * unit(random));
          q[1] = clamp(q[1] + interiorAmplitude * spacing * unit(random));
        }
        else
        {
          q[0] = clamp(q[0] + surfaceAmplitude * spacing * unit(random));
          q[1] = clamp(q[1] + surfaceAmplitude * spacing * unit(random));
        }
        const Vec3 x = model.SurfacePoint(tag, q[0], q[1]);
        std::copy(x.begin(), x.end(), p);
        break;
      }
      case 3:
        for (int k = 0; k < 3; ++k)
        {
          p[k] = clamp(p[k] + interiorAmplitude * spacing * unit(random));
        }
        break;
      default:
        break;
    }
  }
}

} // namespace hcs_test
