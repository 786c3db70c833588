// The geometry interface the core smoother calls: curves and surfaces with parameterizations
// and their first and second derivatives. It is abstract so the core needs no OpenCASCADE header;
// Filters/CAD implements it with OCCT, the tests implement it with closed forms.
//
// Entity tags are 1-based, per dimension, in the order of TopExp::MapShapes
// (TopAbs_VERTEX = dimension 0, TopAbs_EDGE = 1, TopAbs_FACE = 2, TopAbs_SOLID = 3).
// All methods are const and must be safe to call repeatedly in a hot loop; implementations
// cache whatever adaptor or classifier they need per entity at load time.
#pragma once

#include <memory>

namespace hcs
{

struct ParameterRange
{
  double Min = 0.0;
  double Max = 0.0;
  bool Periodic = false; // when true, values outside [Min, Max] wrap with period Max - Min
};

class GeometryModel
{
public:
  virtual ~GeometryModel() = default;

  /// Number of entities of dimension `dim` (0..3). Valid tags are 1..NumberOfEntities(dim).
  virtual int NumberOfEntities(int dim) const = 0;

  /// Length of the diagonal of the model's bounding box: the scale for every tolerance.
  virtual double ModelSize() const = 0;

  /// Position of a CAD vertex.
  virtual void VertexPoint(int tag, double p[3]) const = 0;

  /// Parameter range of an edge (the trimmed range of BRepAdaptor_Curve).
  virtual ParameterRange CurveRange(int tag) const = 0;

  /// Point, first and second derivative of curve `tag` at parameter t (d1, d2 may be null).
  virtual void CurveD2(int tag, double t, double p[3], double d1[3], double d2[3]) const = 0;

  /// Parameter ranges of a face's underlying surface restricted to the face's UV bounds.
  virtual ParameterRange SurfaceURange(int tag) const = 0;
  virtual ParameterRange SurfaceVRange(int tag) const = 0;

  /// Point, first partial derivatives and second partial derivatives of surface `tag` at (u,v).
  /// Any output pointer may be null. Degenerate points (poles, apex) must return finite values.
  virtual void SurfaceD2(int tag,
    double u,
    double v,
    double p[3],
    double du[3],
    double dv[3],
    double duu[3],
    double duv[3],
    double dvv[3]) const = 0;

  /// True when (u,v) lies inside the trimmed face (or on its boundary), not only its surface.
  virtual bool SurfaceContains(int tag, double u, double v) const = 0;

  /// Nearest parameter on curve `tag` to point p. Returns false when the projection failed.
  /// `distance` receives |p - C(t)|.
  virtual bool ProjectOnCurve(int tag, const double p[3], double& t, double& distance) const = 0;

  /// Nearest parameters on face `tag` to point p (restricted to the trimmed face).
  virtual bool ProjectOnSurface(int tag,
    const double p[3],
    double& u,
    double& v,
    double& distance) const = 0;

  /// An independent model of the same geometry (same numbering, same answers) that another
  /// thread may evaluate while this one is in use. The smoother visits the curve and surface
  /// nodes of one colour concurrently with one model per thread. Null (the default) when the
  /// implementation cannot provide one: those stages then run on the calling thread. A model
  /// without mutable state may return a plain copy.
  virtual std::unique_ptr<GeometryModel> CloneForThread() const { return nullptr; }
};

} // namespace hcs
