#include "hcsOCCTModel.h"

#include "hcsFaceClassifier.h"
#include "hcsSurfaceProjector.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Extrema_ExtPC.hxx>
#include <Extrema_POnCurv.hxx>
#include <Geom2d_Curve.hxx>
#include <GeomAbs_SurfaceType.hxx>
#include <Geom_Surface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESControl_Writer.hxx>
#include <Precision.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <ShapeAnalysis.hxx>
#include <ShapeAnalysis_Curve.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopAbs.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Pnt.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec.hxx>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sys/stat.h>
#include <vector>

namespace hcs
{
namespace
{

std::string LowerExtension(const std::string& path)
{
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return {};
  }
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(),
    ext.end(),
    ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string FormatOfExtension(const std::string& ext)
{
  if (ext == "step" || ext == "stp")
  {
    return "STEP";
  }
  if (ext == "iges" || ext == "igs")
  {
    return "IGES";
  }
  if (ext == "brep" || ext == "brp")
  {
    return "BREP";
  }
  return {};
}

void Store(const gp_Pnt& p, double out[3])
{
  if (out)
  {
    out[0] = p.X();
    out[1] = p.Y();
    out[2] = p.Z();
  }
}

// Degenerate parameterizations (pole, apex) give zero derivatives in OCCT's closed forms, but
// offset or swept surfaces can divide by a vanishing length there. The interface promises finite
// values, so anything non-finite becomes zero: the smoother then sees "no motion in this
// direction", which is the right limit at a singular point.
void StoreFinite(const gp_Vec& v, double out[3])
{
  if (!out)
  {
    return;
  }
  out[0] = v.X();
  out[1] = v.Y();
  out[2] = v.Z();
  for (int k = 0; k < 3; ++k)
  {
    if (!std::isfinite(out[k]))
    {
      out[k] = 0.0;
    }
  }
}

void BoxOf(const TopoDS_Shape& shape, std::array<double, 6>& box)
{
  Bnd_Box b;
  // Optimal box without the shape tolerances: a tight box is what ModelSize and the gmsh
  // numbering check need. Triangulations (if any) are ignored, the exact geometry is used.
  BRepBndLib::AddOptimal(shape, b, false, false);
  if (b.IsVoid())
  {
    box.fill(0.0);
    return;
  }
  b.Get(box[0], box[1], box[2], box[3], box[4], box[5]);
}

double Wrap(double t, double min, double max)
{
  const double period = max - min;
  if (!(period > 0.0) || (t >= min && t <= max))
  {
    return t;
  }
  double w = min + std::fmod(t - min, period);
  if (w < min)
  {
    w += period;
  }
  return w;
}

// One wire whose pcurves all run along the sides of the UV box [umin,umax]x[vmin,vmax]: the face
// is the whole box. Checked on samples of every pcurve (a pcurve cutting a corner of the box
// would leave the sides between samples).
bool FaceIsWholeUVBox(const TopoDS_Face& face, double umin, double umax, double vmin, double vmax)
{
  int wires = 0;
  for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next())
  {
    ++wires;
  }
  if (wires != 1)
  {
    return false;
  }
  const double tolU = 1e-7 * std::max(1.0, umax - umin);
  const double tolV = 1e-7 * std::max(1.0, vmax - vmin);
  for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next())
  {
    double first = 0.0, last = 0.0;
    Handle(Geom2d_Curve) pcurve =
      BRep_Tool::CurveOnSurface(TopoDS::Edge(e.Current()), face, first, last);
    if (pcurve.IsNull())
    {
      return false;
    }
    const int samples = 32;
    for (int k = 0; k <= samples; ++k)
    {
      const gp_Pnt2d q = pcurve->Value(first + (last - first) * k / samples);
      const bool onSide = std::abs(q.X() - umin) <= tolU || std::abs(q.X() - umax) <= tolU ||
                          std::abs(q.Y() - vmin) <= tolV || std::abs(q.Y() - vmax) <= tolV;
      if (!onSide)
      {
        return false;
      }
    }
  }
  return true;
}

} // namespace

struct EdgeData
{
  TopoDS_Edge Edge;
  bool Degenerated = false;
  bool Seam = false;
  gp_Pnt DegeneratePoint;
  BRepAdaptor_Curve Curve; // only initialized when not degenerated
  ParameterRange Range;
  double Tolerance = 0.0;
};

struct FaceData
{
  TopoDS_Face Face;
  BRepAdaptor_Surface Surface;
  ParameterRange U, V;
  // Periods of the underlying surface (0 when not periodic), for faces that cover only part of
  // a period: a parameter given one period away is brought back next to the face.
  double UPeriod = 0.0, VPeriod = 0.0;
  double Tolerance = 0.0;
  // The fast classifier, built once from the face's pcurves and shared (read-only) by the
  // per-thread clones: certain answers away from the trimming loops, and the exact
  // BRepClass_FaceClassifier (what SurfaceContainsExact uses) in a thin band around them.
  std::shared_ptr<const FaceClassifier> Polygon;
  // OCCT's own cached classifier, kept only for a face whose loops the polygon cannot close in
  // UV; it asks the exact classifier about every point within its coarse polygon's chord error.
  std::unique_ptr<BRepTopAdaptor_FClass2d> Classifier;
  // True when the face is its whole UV box (one wire running along the box sides: a full
  // cylinder, sphere, torus, an untrimmed B-spline patch). Containment is then a box test, ~20x
  // cheaper than the polygon test on B-spline faces with finely sampled pcurves.
  bool NaturalBounds = false;
  // Projection on a free-form surface (B-spline, extrusion, ...): sample grid + Newton, built
  // once and shared by the clones. Null on planes, cylinders, cones, spheres and tori, where
  // ShapeAnalysis_Surface has closed forms.
  std::shared_ptr<const SurfaceProjector> Projector;
  // ShapeAnalysis_Surface: the closed forms, and the global fallback of the projection; it is
  // stateful (non-const methods), hence mutable and one per face.
  mutable Handle(ShapeAnalysis_Surface) Analysis;
};

namespace
{

// Periodic parameters into the face's range: full-period faces wrap into [Min, Max]; a face on
// part of a periodic surface gets the representative nearest its range (as OCCT's classifiers
// "recadre" on periodic surfaces).
double NextToRange(double t, const ParameterRange& range, double period)
{
  if (range.Periodic)
  {
    return Wrap(t, range.Min, range.Max);
  }
  if (!(period > 0.0) || (t >= range.Min && t <= range.Max))
  {
    return t;
  }
  const double middle = 0.5 * (range.Min + range.Max);
  return t - period * std::round((t - middle) / period);
}

void BringNextToFace(const FaceData& f, double& u, double& v)
{
  u = NextToRange(u, f.U, f.UPeriod);
  v = NextToRange(v, f.V, f.VPeriod);
}

bool HasClosedFormProjection(GeomAbs_SurfaceType type)
{
  return type == GeomAbs_Plane || type == GeomAbs_Cylinder || type == GeomAbs_Cone ||
         type == GeomAbs_Sphere || type == GeomAbs_Torus;
}

bool ExactlyContains(const FaceData& f, double u, double v)
{
  BRepClass_FaceClassifier classifier(f.Face, gp_Pnt2d(u, v), Precision::PConfusion());
  const TopAbs_State state = classifier.State();
  return state == TopAbs_IN || state == TopAbs_ON;
}

} // namespace

struct OCCTModel::Internals
{
  std::string FileName;
  std::string Format;
  TopoDS_Shape Shape;
  std::array<TopTools_IndexedMapOfShape, 4> Maps;
  std::vector<gp_Pnt> Vertices;
  std::vector<EdgeData> Edges;
  std::vector<FaceData> Faces;
  std::array<double, 6> Box{};
  double Size = 0.0;

  const EdgeData* Edge(int tag) const
  {
    return (tag >= 1 && tag <= static_cast<int>(this->Edges.size())) ? &this->Edges[tag - 1]
                                                                     : nullptr;
  }
  const FaceData* Face(int tag) const
  {
    return (tag >= 1 && tag <= static_cast<int>(this->Faces.size())) ? &this->Faces[tag - 1]
                                                                     : nullptr;
  }
  bool BuildCaches(std::string& error);
  bool CopyForThread(const Internals& from);
  bool ProjectOnFaceByDistance(const FaceData& face, const gp_Pnt& p, double& u, double& v) const;
};

OCCTModel::OCCTModel()
  : Impl(new Internals)
{
}

OCCTModel::~OCCTModel() = default;

std::unique_ptr<OCCTModel> OCCTModel::Load(const std::string& path, std::string& error)
{
  error.clear();
  struct stat info;
  if (path.empty() || ::stat(path.c_str(), &info) != 0)
  {
    error = "CAD file '" + path + "' does not exist";
    return nullptr;
  }
  if (!S_ISREG(info.st_mode))
  {
    error = "CAD file '" + path + "' is not a regular file";
    return nullptr;
  }
  if (!std::ifstream(path).good())
  {
    error = "CAD file '" + path + "' cannot be opened for reading (permissions?)";
    return nullptr;
  }
  const std::string format = FormatOfExtension(LowerExtension(path));
  if (format.empty())
  {
    error = "CAD file '" + path +
            "' has an unknown extension (expected .step/.stp, .iges/.igs or .brep/.brp)";
    return nullptr;
  }

  std::unique_ptr<OCCTModel> model(new OCCTModel);
  Internals& d = *model->Impl;
  d.FileName = path;
  d.Format = format;
  try
  {
    if (format == "STEP")
    {
      STEPControl_Reader reader;
      if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
      {
        error = "CAD file '" + path + "' is not a readable STEP file";
        return nullptr;
      }
      if (reader.TransferRoots() == 0)
      {
        error = "STEP file '" + path + "' contains no transferable shape";
        return nullptr;
      }
      d.Shape = reader.OneShape();
    }
    else if (format == "IGES")
    {
      IGESControl_Reader reader;
      if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
      {
        error = "CAD file '" + path + "' is not a readable IGES file";
        return nullptr;
      }
      if (reader.TransferRoots() == 0)
      {
        error = "IGES file '" + path + "' contains no transferable shape";
        return nullptr;
      }
      d.Shape = reader.OneShape();
    }
    else
    {
      BRep_Builder builder;
      if (!BRepTools::Read(d.Shape, path.c_str(), builder))
      {
        error = "CAD file '" + path + "' is not a readable BREP file";
        return nullptr;
      }
    }
  }
  catch (const Standard_Failure& failure)
  {
    error = "OpenCASCADE failed to read '" + path + "' as " + format + ": " +
            (failure.GetMessageString() ? failure.GetMessageString() : "unknown error");
    return nullptr;
  }
  if (d.Shape.IsNull())
  {
    error = "CAD file '" + path + "' produced no shape";
    return nullptr;
  }
  if (!d.BuildCaches(error))
  {
    error = "CAD file '" + path + "': " + error;
    return nullptr;
  }
  return model;
}

std::unique_ptr<GeometryModel> OCCTModel::CloneForThread() const
{
  std::unique_ptr<OCCTModel> clone(new OCCTModel);
  try
  {
    if (!clone->Impl->CopyForThread(*this->Impl))
    {
      return nullptr;
    }
  }
  catch (const Standard_Failure&)
  {
    return nullptr;
  }
  return clone;
}

bool OCCTModel::Internals::BuildCaches(std::string& error)
{
  const TopAbs_ShapeEnum kinds[4] = { TopAbs_VERTEX, TopAbs_EDGE, TopAbs_FACE, TopAbs_SOLID };
  for (int dim = 0; dim < 4; ++dim)
  {
    TopExp::MapShapes(this->Shape, kinds[dim], this->Maps[dim]);
  }
  if (this->Maps[0].IsEmpty() && this->Maps[1].IsEmpty() && this->Maps[2].IsEmpty())
  {
    error = "the shape is empty (no vertices, edges or faces)";
    return false;
  }
  try
  {
    for (int i = 1; i <= this->Maps[0].Extent(); ++i)
    {
      this->Vertices.push_back(BRep_Tool::Pnt(TopoDS::Vertex(this->Maps[0](i))));
    }

    // Seams: an edge that is closed on some face (BRep_Tool::IsClosed) is the seam of a periodic
    // surface; its pcurves differ by one period on the two sides.
    std::vector<bool> seam(this->Maps[1].Extent() + 1, false);
    for (int f = 1; f <= this->Maps[2].Extent(); ++f)
    {
      const TopoDS_Face& face = TopoDS::Face(this->Maps[2](f));
      for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next())
      {
        const TopoDS_Edge& edge = TopoDS::Edge(e.Current());
        if (BRep_Tool::IsClosed(edge, face))
        {
          const int index = this->Maps[1].FindIndex(edge);
          if (index > 0)
          {
            seam[index] = true;
          }
        }
      }
    }

    this->Edges = std::vector<EdgeData>(this->Maps[1].Extent());
    for (int i = 1; i <= this->Maps[1].Extent(); ++i)
    {
      EdgeData& e = this->Edges[i - 1];
      e.Edge = TopoDS::Edge(this->Maps[1](i));
      e.Seam = seam[i];
      e.Tolerance = BRep_Tool::Tolerance(e.Edge);
      e.Degenerated = BRep_Tool::Degenerated(e.Edge);
      double first = 0.0, last = 0.0;
      BRep_Tool::Range(e.Edge, first, last);
      if (e.Degenerated)
      {
        TopoDS_Vertex v0, v1;
        TopExp::Vertices(e.Edge, v0, v1);
        e.DegeneratePoint = v0.IsNull() ? gp_Pnt() : BRep_Tool::Pnt(v0);
        e.Range.Min = std::min(first, last);
        e.Range.Max = std::max(first, last);
        continue;
      }
      e.Curve.Initialize(e.Edge);
      e.Range.Min = e.Curve.FirstParameter();
      e.Range.Max = e.Curve.LastParameter();
      // "Periodic" in the interface means "wraps with period Max - Min": only an edge that covers
      // a full period of a periodic curve (a full circle) qualifies; an arc does not.
      if (e.Curve.IsPeriodic())
      {
        const double period = e.Curve.Period();
        e.Range.Periodic =
          std::abs((e.Range.Max - e.Range.Min) - period) <= 1e-9 * std::max(1.0, period);
      }
    }

    this->Faces = std::vector<FaceData>(this->Maps[2].Extent());
    for (int i = 1; i <= this->Maps[2].Extent(); ++i)
    {
      FaceData& f = this->Faces[i - 1];
      f.Face = TopoDS::Face(this->Maps[2](i));
      f.Tolerance = BRep_Tool::Tolerance(f.Face);
      f.Surface.Initialize(f.Face, true);
      double umin = 0, umax = 0, vmin = 0, vmax = 0;
      // Exact bounds of the trimming loops' pcurves. BRepTools::UVBounds boxes the pcurves'
      // control polygons, which for B-spline pcurves can be 30% wider than the face; gmsh
      // reports these exact bounds too, so mesh parameters and ranges agree.
      ShapeAnalysis::GetFaceUVBounds(f.Face, umin, umax, vmin, vmax);
      f.U = { umin, umax, false };
      f.V = { vmin, vmax, false };
      // Same rule as for edges: periodic only if the face spans the whole period (a full
      // cylinder with a seam); then the range is exactly one period starting at umin.
      if (f.Surface.IsUPeriodic())
      {
        const double period = f.Surface.UPeriod();
        if (std::abs((umax - umin) - period) <= 1e-6 * std::max(1.0, period))
        {
          f.U = { umin, umin + period, true };
        }
      }
      if (f.Surface.IsVPeriodic())
      {
        const double period = f.Surface.VPeriod();
        if (std::abs((vmax - vmin) - period) <= 1e-6 * std::max(1.0, period))
        {
          f.V = { vmin, vmin + period, true };
        }
      }
      f.UPeriod = f.Surface.IsUPeriodic() ? f.Surface.UPeriod() : 0.0;
      f.VPeriod = f.Surface.IsVPeriodic() ? f.Surface.VPeriod() : 0.0;
      f.NaturalBounds = FaceIsWholeUVBox(f.Face, umin, umax, vmin, vmax);
      if (!f.NaturalBounds)
      {
        auto polygon = std::make_shared<FaceClassifier>();
        if (polygon->Build(f.Face))
        {
          f.Polygon = std::move(polygon);
        }
        else
        {
          // 2D tolerance: parametric confusion, so points on the trimming loops count as ON
          // (inside) while points a visible distance outside are OUT.
          f.Classifier.reset(new BRepTopAdaptor_FClass2d(f.Face, Precision::PConfusion()));
        }
      }
      f.Analysis = new ShapeAnalysis_Surface(BRep_Tool::Surface(f.Face));
      if (!HasClosedFormProjection(f.Surface.GetType()))
      {
        auto projector = std::make_shared<SurfaceProjector>();
        projector->Build(f.Surface, f.U, f.V);
        f.Projector = std::move(projector);
      }
    }
  }
  catch (const Standard_Failure& failure)
  {
    error = std::string("OpenCASCADE failed while indexing the shape: ") +
            (failure.GetMessageString() ? failure.GetMessageString() : "unknown error");
    return false;
  }

  BoxOf(this->Shape, this->Box);
  const double dx = this->Box[3] - this->Box[0];
  const double dy = this->Box[4] - this->Box[1];
  const double dz = this->Box[5] - this->Box[2];
  this->Size = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(this->Size > 0.0))
  {
    error = "the shape has a zero-size bounding box";
    return false;
  }
  return true;
}

// The per-thread part of a model: the same shape, numbering, ranges and classifier polygons,
// with its own adaptors (OCCT's B-spline evaluation caches live in them) and projection state.
// Much cheaper than BuildCaches: no UV-bound optimisation, no pcurve sampling.
bool OCCTModel::Internals::CopyForThread(const Internals& from)
{
  this->FileName = from.FileName;
  this->Format = from.Format;
  this->Shape = from.Shape;
  this->Maps = from.Maps;
  this->Vertices = from.Vertices;
  this->Box = from.Box;
  this->Size = from.Size;
  this->Edges = std::vector<EdgeData>(from.Edges.size());
  for (std::size_t i = 0; i < from.Edges.size(); ++i)
  {
    const EdgeData& source = from.Edges[i];
    EdgeData& e = this->Edges[i];
    e.Edge = source.Edge;
    e.Degenerated = source.Degenerated;
    e.Seam = source.Seam;
    e.DegeneratePoint = source.DegeneratePoint;
    e.Range = source.Range;
    e.Tolerance = source.Tolerance;
    if (!e.Degenerated)
    {
      e.Curve.Initialize(e.Edge);
    }
  }
  this->Faces = std::vector<FaceData>(from.Faces.size());
  for (std::size_t i = 0; i < from.Faces.size(); ++i)
  {
    const FaceData& source = from.Faces[i];
    FaceData& f = this->Faces[i];
    f.Face = source.Face;
    f.Surface.Initialize(f.Face, true);
    f.U = source.U;
    f.V = source.V;
    f.UPeriod = source.UPeriod;
    f.VPeriod = source.VPeriod;
    f.Tolerance = source.Tolerance;
    f.Polygon = source.Polygon;
    f.Projector = source.Projector;
    f.NaturalBounds = source.NaturalBounds;
    if (source.Classifier)
    {
      f.Classifier.reset(new BRepTopAdaptor_FClass2d(f.Face, Precision::PConfusion()));
    }
    f.Analysis = new ShapeAnalysis_Surface(BRep_Tool::Surface(f.Face));
  }
  return true;
}

int OCCTModel::NumberOfEntities(int dim) const
{
  return (dim >= 0 && dim <= 3) ? this->Impl->Maps[dim].Extent() : 0;
}

double OCCTModel::ModelSize() const
{
  return this->Impl->Size;
}

void OCCTModel::VertexPoint(int tag, double p[3]) const
{
  if (tag >= 1 && tag <= static_cast<int>(this->Impl->Vertices.size()))
  {
    Store(this->Impl->Vertices[tag - 1], p);
  }
  else
  {
    p[0] = p[1] = p[2] = std::numeric_limits<double>::quiet_NaN();
  }
}

ParameterRange OCCTModel::CurveRange(int tag) const
{
  const EdgeData* e = this->Impl->Edge(tag);
  return e ? e->Range : ParameterRange{};
}

void OCCTModel::CurveD2(int tag, double t, double p[3], double d1[3], double d2[3]) const
{
  const EdgeData* e = this->Impl->Edge(tag);
  if (!e || e->Degenerated)
  {
    const gp_Pnt point = e ? e->DegeneratePoint : gp_Pnt();
    Store(point, p);
    StoreFinite(gp_Vec(0, 0, 0), d1);
    StoreFinite(gp_Vec(0, 0, 0), d2);
    return;
  }
  gp_Pnt point;
  gp_Vec v1, v2;
  try
  {
    e->Curve.D2(t, point, v1, v2);
  }
  catch (const Standard_Failure&)
  {
    // An evaluation OCCT refuses (a singular offset curve, a parameter far outside a B-spline):
    // NaN makes the smoother reject the trial instead of an exception unwinding through it.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    point.SetCoord(nan, nan, nan);
  }
  Store(point, p);
  StoreFinite(v1, d1);
  StoreFinite(v2, d2);
}

ParameterRange OCCTModel::SurfaceURange(int tag) const
{
  const FaceData* f = this->Impl->Face(tag);
  return f ? f->U : ParameterRange{};
}

ParameterRange OCCTModel::SurfaceVRange(int tag) const
{
  const FaceData* f = this->Impl->Face(tag);
  return f ? f->V : ParameterRange{};
}

void OCCTModel::SurfaceD2(int tag,
  double u,
  double v,
  double p[3],
  double du[3],
  double dv[3],
  double duu[3],
  double duv[3],
  double dvv[3]) const
{
  const FaceData* f = this->Impl->Face(tag);
  if (!f)
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double* out : { p, du, dv, duu, duv, dvv })
    {
      if (out)
      {
        out[0] = out[1] = out[2] = nan;
      }
    }
    return;
  }
  gp_Pnt point;
  gp_Vec vu, vv, vuu, vvv, vuv;
  try
  {
    f->Surface.D2(u, v, point, vu, vv, vuu, vvv, vuv);
  }
  catch (const Standard_Failure&)
  {
    // As in CurveD2: a NaN point is a rejected trial, not an exception through the smoother.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    point.SetCoord(nan, nan, nan);
  }
  Store(point, p);
  StoreFinite(vu, du);
  StoreFinite(vv, dv);
  StoreFinite(vuu, duu);
  StoreFinite(vuv, duv);
  StoreFinite(vvv, dvv);
}

bool OCCTModel::SurfaceContains(int tag, double u, double v) const
{
  const FaceData* f = this->Impl->Face(tag);
  if (!f)
  {
    return false;
  }
  BringNextToFace(*f, u, v);
  if (f->NaturalBounds)
  {
    const double slack = Precision::PConfusion();
    return u >= f->U.Min - slack && u <= f->U.Max + slack && v >= f->V.Min - slack &&
           v <= f->V.Max + slack;
  }
  if (f->Polygon)
  {
    switch (f->Polygon->Classify(u, v))
    {
      case FaceClassifier::Answer::Inside:
        return true;
      case FaceClassifier::Answer::Outside:
        return false;
      case FaceClassifier::Answer::Uncertain:
        break;
    }
    return ExactlyContains(*f, u, v);
  }
  const TopAbs_State state = f->Classifier->Perform(gp_Pnt2d(u, v), true);
  return state == TopAbs_IN || state == TopAbs_ON;
}

bool OCCTModel::HasNaturalBounds(int tag) const
{
  const FaceData* f = this->Impl->Face(tag);
  return f && f->NaturalBounds;
}

bool OCCTModel::SurfaceContainsExact(int tag, double u, double v) const
{
  const FaceData* f = this->Impl->Face(tag);
  if (!f)
  {
    return false;
  }
  BringNextToFace(*f, u, v);
  return ExactlyContains(*f, u, v);
}

bool OCCTModel::ProjectOnCurve(int tag, const double p[3], double& t, double& distance) const
{
  const EdgeData* e = this->Impl->Edge(tag);
  if (!e)
  {
    return false;
  }
  const gp_Pnt point(p[0], p[1], p[2]);
  if (e->Degenerated)
  {
    t = 0.5 * (e->Range.Min + e->Range.Max);
    distance = point.Distance(e->DegeneratePoint);
    return true;
  }
  try
  {
    // All extrema of the distance restricted to the edge range (Extrema_ExtPC on the adaptor),
    // plus the two end points, which are the answer whenever the perpendicular foot lies beyond
    // the edge (the underlying curve of a line edge is infinite).
    const double tMin = e->Range.Min, tMax = e->Range.Max;
    double bestSquare = std::numeric_limits<double>::infinity();
    double param = tMin;
    Extrema_ExtPC extrema(point, e->Curve, tMin, tMax);
    if (extrema.IsDone())
    {
      for (int i = 1; i <= extrema.NbExt(); ++i)
      {
        const double d2 = extrema.SquareDistance(i);
        if (d2 < bestSquare)
        {
          bestSquare = d2;
          param = extrema.Point(i).Parameter();
        }
      }
    }
    if (!std::isfinite(bestSquare))
    {
      // Extrema can fail on odd curves; ShapeAnalysis_Curve is the robust (slower) fallback.
      gp_Pnt foot;
      ShapeAnalysis_Curve analysis;
      analysis.Project(e->Curve, point, Precision::Confusion(), foot, param, true);
      param = std::min(std::max(param, tMin), tMax);
      bestSquare = point.SquareDistance(e->Curve.Value(param));
    }
    for (double end : { tMin, tMax })
    {
      const double d2 = point.SquareDistance(e->Curve.Value(end));
      if (d2 < bestSquare)
      {
        bestSquare = d2;
        param = end;
      }
    }
    if (!std::isfinite(bestSquare))
    {
      return false;
    }
    t = param;
    distance = std::sqrt(bestSquare);
    return true;
  }
  catch (const Standard_Failure&)
  {
    return false;
  }
}

bool OCCTModel::Internals::ProjectOnFaceByDistance(const FaceData& face,
  const gp_Pnt& p,
  double& u,
  double& v) const
{
  // Slow but exact on the trimmed face: the nearest point of the face as a BRep shape. When the
  // nearest point is on the boundary, BRepExtrema reports the edge or vertex; its (u,v) on this
  // face comes from the edge's pcurve or the vertex parameters.
  BRepExtrema_DistShapeShape dist(BRepBuilderAPI_MakeVertex(p).Vertex(), face.Face);
  if (!dist.IsDone() || dist.NbSolution() < 1)
  {
    return false;
  }
  switch (dist.SupportTypeShape2(1))
  {
    case BRepExtrema_IsInFace:
      dist.ParOnFaceS2(1, u, v);
      return true;
    case BRepExtrema_IsOnEdge:
    {
      double t = 0.0;
      dist.ParOnEdgeS2(1, t);
      // The support edge may be oriented differently from the edge inside the face; look it up
      // in the face to get the matching pcurve.
      const TopoDS_Shape support = dist.SupportOnShape2(1);
      for (TopExp_Explorer ex(face.Face, TopAbs_EDGE); ex.More(); ex.Next())
      {
        if (ex.Current().IsSame(support))
        {
          double f = 0.0, l = 0.0;
          Handle(Geom2d_Curve) pcurve =
            BRep_Tool::CurveOnSurface(TopoDS::Edge(ex.Current()), face.Face, f, l);
          if (!pcurve.IsNull())
          {
            const gp_Pnt2d uv = pcurve->Value(t);
            u = uv.X();
            v = uv.Y();
            return true;
          }
        }
      }
      break;
    }
    case BRepExtrema_IsVertex:
    {
      const gp_Pnt2d uv = BRep_Tool::Parameters(TopoDS::Vertex(dist.SupportOnShape2(1)), face.Face);
      u = uv.X();
      v = uv.Y();
      return true;
    }
  }
  // Last resort: the nearest point in 3D projected onto the surface.
  const gp_Pnt2d uv = face.Analysis->ValueOfUV(dist.PointOnShape2(1), Precision::Confusion());
  u = uv.X();
  v = uv.Y();
  return true;
}

bool OCCTModel::ProjectOnSurface(int tag,
  const double p[3],
  double& u,
  double& v,
  double& distance) const
{
  const FaceData* f = this->Impl->Face(tag);
  if (!f)
  {
    return false;
  }
  const gp_Pnt point(p[0], p[1], p[2]);
  try
  {
    // Fast path: projection on the untrimmed surface, accepted when the foot is inside the
    // trimmed face. Free-form surfaces: grid start + Newton; closed forms and Newton's failures:
    // ShapeAnalysis_Surface (which handles singularities and seams).
    double pu = 0.0, pv = 0.0;
    if (!f->Projector || !f->Projector->Project(f->Surface, point, pu, pv))
    {
      const gp_Pnt2d uv = f->Analysis->ValueOfUV(point, Precision::Confusion());
      pu = uv.X();
      pv = uv.Y();
    }
    BringNextToFace(*f, pu, pv);
    if (this->SurfaceContains(tag, pu, pv))
    {
      u = pu;
      v = pv;
      distance = point.Distance(f->Surface.Value(u, v));
      return std::isfinite(distance);
    }
    // The foot is in a hole or outside the trimming loops: the nearest point of the trimmed face
    // is on its boundary (or elsewhere on the face), found by the exact shape distance.
    if (!this->Impl->ProjectOnFaceByDistance(*f, point, pu, pv))
    {
      return false;
    }
    u = pu;
    v = pv;
    distance = point.Distance(f->Surface.Value(u, v));
    return std::isfinite(distance);
  }
  catch (const Standard_Failure&)
  {
    return false;
  }
}

bool OCCTModel::ProjectOnSurfaceExact(int tag,
  const double p[3],
  double& u,
  double& v,
  double& distance) const
{
  const FaceData* f = this->Impl->Face(tag);
  if (!f)
  {
    return false;
  }
  const gp_Pnt point(p[0], p[1], p[2]);
  try
  {
    if (!this->Impl->ProjectOnFaceByDistance(*f, point, u, v))
    {
      return false;
    }
    distance = point.Distance(f->Surface.Value(u, v));
    return std::isfinite(distance);
  }
  catch (const Standard_Failure&)
  {
    return false;
  }
}

const std::string& OCCTModel::FileName() const
{
  return this->Impl->FileName;
}

const std::string& OCCTModel::Format() const
{
  return this->Impl->Format;
}

void OCCTModel::Bounds(double min[3], double max[3]) const
{
  for (int k = 0; k < 3; ++k)
  {
    min[k] = this->Impl->Box[k];
    max[k] = this->Impl->Box[k + 3];
  }
}

bool OCCTModel::EntityBounds(int dim, int tag, double min[3], double max[3]) const
{
  if (dim < 0 || dim > 3 || tag < 1 || tag > this->Impl->Maps[dim].Extent())
  {
    return false;
  }
  std::array<double, 6> box{};
  if (dim == 0)
  {
    const gp_Pnt& p = this->Impl->Vertices[tag - 1];
    box = { p.X(), p.Y(), p.Z(), p.X(), p.Y(), p.Z() };
  }
  else
  {
    BoxOf(this->Impl->Maps[dim](tag), box);
  }
  for (int k = 0; k < 3; ++k)
  {
    min[k] = box[k];
    max[k] = box[k + 3];
  }
  return true;
}

bool OCCTModel::IsDegeneratedCurve(int tag) const
{
  const EdgeData* e = this->Impl->Edge(tag);
  return e && e->Degenerated;
}

bool OCCTModel::IsSeamCurve(int tag) const
{
  const EdgeData* e = this->Impl->Edge(tag);
  return e && e->Seam;
}

double OCCTModel::EntityTolerance(int dim, int tag) const
{
  if (dim == 0 && tag >= 1 && tag <= this->Impl->Maps[0].Extent())
  {
    return BRep_Tool::Tolerance(TopoDS::Vertex(this->Impl->Maps[0](tag)));
  }
  if (dim == 1)
  {
    const EdgeData* e = this->Impl->Edge(tag);
    return e ? e->Tolerance : 0.0;
  }
  if (dim == 2)
  {
    const FaceData* f = this->Impl->Face(tag);
    return f ? f->Tolerance : 0.0;
  }
  return 0.0;
}

bool OCCTModel::Write(const std::string& path, std::string& error) const
{
  error.clear();
  const std::string format = FormatOfExtension(LowerExtension(path));
  try
  {
    if (format == "STEP")
    {
      STEPControl_Writer writer;
      if (writer.Transfer(this->Impl->Shape, STEPControl_AsIs) != IFSelect_RetDone ||
          writer.Write(path.c_str()) != IFSelect_RetDone)
      {
        error = "cannot write STEP file '" + path + "'";
        return false;
      }
      return true;
    }
    if (format == "IGES")
    {
      IGESControl_Controller::Init();
      IGESControl_Writer writer("MM", 1); // mode 1: BRep entities (faces, shells, solids)
      if (!writer.AddShape(this->Impl->Shape))
      {
        error = "cannot convert the shape to IGES";
        return false;
      }
      writer.ComputeModel();
      if (!writer.Write(path.c_str()))
      {
        error = "cannot write IGES file '" + path + "'";
        return false;
      }
      return true;
    }
    if (format == "BREP")
    {
      if (!BRepTools::Write(this->Impl->Shape, path.c_str()))
      {
        error = "cannot write BREP file '" + path + "'";
        return false;
      }
      return true;
    }
  }
  catch (const Standard_Failure& failure)
  {
    error = std::string("OpenCASCADE failed to write '") + path +
            "': " + (failure.GetMessageString() ? failure.GetMessageString() : "unknown error");
    return false;
  }
  error = "unknown CAD extension in '" + path + "'";
  return false;
}

} // namespace hcs
