// An orthonormal frame of a plane, to evaluate 2D elements (triangles, quadrilaterals) that live
// in 3D space with in-plane coordinates.
//
// Why ONE frame per mesh: a 2D element is inverted when its orientation disagrees with the
// mesh's. A per-cell normal always agrees with its own cell, so it would hide inversion; the
// mesh normal (normalised sum of the cells' vector areas, Newell's formula) keeps the majority
// orientation positive and the flipped cells negative.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace hcs
{

struct PlanarFrame
{
  Eigen::Vector3d Origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d U = Eigen::Vector3d::UnitX();
  Eigen::Vector3d V = Eigen::Vector3d::UnitY();
  Eigen::Vector3d Normal = Eigen::Vector3d::UnitZ();

  /// Right-handed frame (U, V, Normal) with the given normal (need not be unit; must be
  /// non-zero). U is chosen stably from the coordinate axis least aligned with the normal.
  static PlanarFrame FromNormal(const Eigen::Vector3d& normal,
    const Eigen::Vector3d& origin = Eigen::Vector3d::Zero())
  {
    PlanarFrame frame;
    frame.Origin = origin;
    frame.Normal = normal.normalized();
    Eigen::Index axis = 0;
    frame.Normal.cwiseAbs().minCoeff(&axis);
    const Eigen::Vector3d helper = Eigen::Vector3d::Unit(axis);
    frame.U = (helper - helper.dot(frame.Normal) * frame.Normal).normalized();
    frame.V = frame.Normal.cross(frame.U);
    return frame;
  }

  /// In-plane coordinates (2 doubles) of a 3D point.
  void Project(const double p[3], double uv[2]) const
  {
    const Eigen::Vector3d d = Eigen::Map<const Eigen::Vector3d>(p) - Origin;
    uv[0] = d.dot(U);
    uv[1] = d.dot(V);
  }

  /// The 3D point of in-plane coordinates (u, v) (on the plane).
  Eigen::Vector3d Lift(double u, double v) const { return Origin + u * U + v * V; }
};

/// Vector area of a polygon with `n` vertices (3 doubles each, in order): Newell's formula,
/// 1/2 sum_i p_i x p_{i+1}. Its direction is the right-hand normal; its norm the area of a
/// planar polygon.
inline Eigen::Vector3d PolygonVectorArea(const double* const* vertices, int n)
{
  // Relative to the first vertex: same result, no cancellation far from the origin.
  const Eigen::Map<const Eigen::Vector3d> p0(vertices[0]);
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  for (int i = 1; i + 1 < n; ++i)
  {
    const Eigen::Map<const Eigen::Vector3d> p(vertices[i]);
    const Eigen::Map<const Eigen::Vector3d> q(vertices[i + 1]);
    area += (p - p0).cross(q - p0);
  }
  return 0.5 * area;
}

} // namespace hcs
