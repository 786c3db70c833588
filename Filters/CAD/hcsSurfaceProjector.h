// Nearest point of a free-form surface (B-spline, Bezier, extrusion, revolution, offset) to a 3D
// point, from a grid of samples built once per face and Newton's method on the squared distance.
//
// ShapeAnalysis_Surface::ValueOfUV answers the same question for any surface but, on a B-spline
// patch, runs a global Extrema search (and iso-curve projections when that is not precise
// enough) on every call: ~100 us, against well under a microsecond for its closed forms on
// planes, cylinders, cones, spheres and tori. The smoother projects points that lie next to the
// face, so a local method from a good start does: the grid's nearest samples that are local
// minima of the sampled distance start Newton (modified where the Hessian is indefinite, with a
// backtracking line search, kept inside the face's UV box); the best foot wins. The grid is
// immutable after Build and shared by the per-thread model clones; evaluation goes through the
// caller's (per-thread) adaptor.
#pragma once

#include "hcsGeometryModel.h"

#include <vector>

class BRepAdaptor_Surface;
class gp_Pnt;

namespace hcs
{

class SurfaceProjector
{
public:
  /// Samples the surface over the face's UV box (four samples per polynomial span, 9 to 65 per
  /// direction).
  void Build(const BRepAdaptor_Surface& surface, const ParameterRange& u, const ParameterRange& v);

  /// Nearest (u,v) of the untrimmed surface restricted to the UV box. False when Newton did not
  /// settle (the caller then uses a global method).
  bool Project(const BRepAdaptor_Surface& surface, const gp_Pnt& p, double& u, double& v) const;

private:
  bool Newton(const BRepAdaptor_Surface& surface, const gp_Pnt& p, double& u, double& v) const;

  ParameterRange U, V;
  int NU = 0, NV = 0;
  std::vector<double> Samples; // xyz of sample (i, j) at 3 * (j * NU + i)
};

} // namespace hcs
