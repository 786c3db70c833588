#include "hcsSurfaceProjector.h"

#include <BRepAdaptor_Surface.hxx>
#include <GeomAbs_Shape.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace hcs
{
namespace
{

int SamplesAlong(int intervals)
{
  return std::min(65, std::max(9, 4 * intervals + 1));
}

double SquaredDistance(const BRepAdaptor_Surface& surface, const gp_Pnt& p, double u, double v)
{
  return surface.Value(u, v).SquareDistance(p);
}

} // namespace

void SurfaceProjector::Build(const BRepAdaptor_Surface& surface,
  const ParameterRange& u,
  const ParameterRange& v)
{
  this->U = u;
  this->V = v;
  this->NU = SamplesAlong(surface.NbUIntervals(GeomAbs_CN));
  this->NV = SamplesAlong(surface.NbVIntervals(GeomAbs_CN));
  this->Samples.resize(3 * static_cast<std::size_t>(this->NU) * this->NV);
  for (int j = 0; j < this->NV; ++j)
  {
    for (int i = 0; i < this->NU; ++i)
    {
      const gp_Pnt p = surface.Value(
        u.Min + (u.Max - u.Min) * i / (this->NU - 1), v.Min + (v.Max - v.Min) * j / (this->NV - 1));
      double* x = &this->Samples[3 * (static_cast<std::size_t>(j) * this->NU + i)];
      x[0] = p.X();
      x[1] = p.Y();
      x[2] = p.Z();
    }
  }
}

bool SurfaceProjector::Project(const BRepAdaptor_Surface& surface,
  const gp_Pnt& p,
  double& u,
  double& v) const
{
  if (this->Samples.empty())
  {
    return false;
  }
  // Starts: the two nearest samples that are local minima of the sampled distance (each basin of
  // the distance gets its own Newton run; two cover a point between two nearby sheets).
  const int nu = this->NU, nv = this->NV;
  std::vector<double> d2(static_cast<std::size_t>(nu) * nv);
  for (std::size_t k = 0; k < d2.size(); ++k)
  {
    const double* x = &this->Samples[3 * k];
    const double dx = x[0] - p.X(), dy = x[1] - p.Y(), dz = x[2] - p.Z();
    d2[k] = dx * dx + dy * dy + dz * dz;
  }
  std::pair<double, int> starts[2] = { { std::numeric_limits<double>::infinity(), -1 },
    { std::numeric_limits<double>::infinity(), -1 } };
  for (int j = 0; j < nv; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      const double here = d2[static_cast<std::size_t>(j) * nu + i];
      bool minimum = true;
      for (int b = std::max(0, j - 1); b <= std::min(nv - 1, j + 1) && minimum; ++b)
      {
        for (int a = std::max(0, i - 1); a <= std::min(nu - 1, i + 1); ++a)
        {
          if (d2[static_cast<std::size_t>(b) * nu + a] < here)
          {
            minimum = false;
            break;
          }
        }
      }
      if (!minimum)
      {
        continue;
      }
      const std::pair<double, int> candidate{ here, j * nu + i };
      if (candidate < starts[0])
      {
        starts[1] = starts[0];
        starts[0] = candidate;
      }
      else if (candidate < starts[1])
      {
        starts[1] = candidate;
      }
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& start : starts)
  {
    if (start.second < 0)
    {
      continue;
    }
    const int i = start.second % nu, j = start.second / nu;
    double su = this->U.Min + (this->U.Max - this->U.Min) * i / (nu - 1);
    double sv = this->V.Min + (this->V.Max - this->V.Min) * j / (nv - 1);
    if (!this->Newton(surface, p, su, sv))
    {
      continue;
    }
    const double found = SquaredDistance(surface, p, su, sv);
    if (found < best)
    {
      best = found;
      u = su;
      v = sv;
    }
  }
  return std::isfinite(best);
}

bool SurfaceProjector::Newton(const BRepAdaptor_Surface& surface,
  const gp_Pnt& p,
  double& u,
  double& v) const
{
  auto clampU = [this](double x)
  { return this->U.Periodic ? x : std::min(this->U.Max, std::max(this->U.Min, x)); };
  auto clampV = [this](double x)
  { return this->V.Periodic ? x : std::min(this->V.Max, std::max(this->V.Min, x)); };
  double f = SquaredDistance(surface, p, u, v);
  for (int iteration = 0; iteration < 50; ++iteration)
  {
    gp_Pnt s;
    gp_Vec su, sv, suu, svv, suv;
    surface.D2(u, v, s, su, sv, suu, svv, suv);
    const gp_Vec r(p, s);
    const double g[2] = { su.Dot(r), sv.Dot(r) };
    // Newton's Hessian of |S - p|^2 / 2; where it is not positive definite (far from the
    // surface, beyond a focal point) the Gauss-Newton part J^T J alone, which always descends.
    double h[3] = { su.Dot(su) + suu.Dot(r), su.Dot(sv) + suv.Dot(r), sv.Dot(sv) + svv.Dot(r) };
    if (!(h[0] > 0.0 && h[0] * h[2] - h[1] * h[1] > 0.0))
    {
      h[0] = su.Dot(su);
      h[1] = su.Dot(sv);
      h[2] = sv.Dot(sv);
    }
    // A collapsed direction (a pole) leaves J^T J singular: a tiny ridge keeps the solve defined.
    const double ridge = 1e-12 * (h[0] + h[2]) + std::numeric_limits<double>::min();
    h[0] += ridge;
    h[2] += ridge;
    const double det = h[0] * h[2] - h[1] * h[1];
    double du = -(h[2] * g[0] - h[1] * g[1]) / det;
    double dv = -(h[0] * g[1] - h[1] * g[0]) / det;
    if (!std::isfinite(du) || !std::isfinite(dv))
    {
      return false;
    }
    // On a side of the box with the step pointing out: minimise along the side instead.
    const bool uBlocked =
      !this->U.Periodic && ((u >= this->U.Max && du > 0.0) || (u <= this->U.Min && du < 0.0));
    const bool vBlocked =
      !this->V.Periodic && ((v >= this->V.Max && dv > 0.0) || (v <= this->V.Min && dv < 0.0));
    if (uBlocked && vBlocked)
    {
      return true; // a corner of the box is the minimum
    }
    if (uBlocked)
    {
      du = 0.0;
      dv = -g[1] / h[2];
    }
    else if (vBlocked)
    {
      dv = 0.0;
      du = -g[0] / h[0];
    }
    // Backtracking inside the UV box: the first step that does not increase the distance (near
    // the foot the distance changes by less than its round-off, and the full Newton steps that
    // still sharpen the foot must be taken).
    bool decreased = false;
    double nu = u, nv = v, nf = f;
    for (int k = 0; k < 40 && !decreased; ++k, du *= 0.5, dv *= 0.5)
    {
      nu = clampU(u + du);
      nv = clampV(v + dv);
      nf = SquaredDistance(surface, p, nu, nv);
      decreased = nf <= f;
    }
    // Settled: no decrease is possible (a minimum, possibly on the box) or the step is below
    // round-off in 3D.
    const double moved = std::abs(nu - u) * su.Magnitude() + std::abs(nv - v) * sv.Magnitude();
    if (!decreased || moved <= 1e-14 * (1.0 + std::sqrt(f) + gp_Vec(s.XYZ()).Magnitude()))
    {
      if (decreased)
      {
        u = nu;
        v = nv;
      }
      return true;
    }
    u = nu;
    v = nv;
    f = nf;
  }
  return false;
}

} // namespace hcs
