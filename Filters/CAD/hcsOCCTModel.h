// hcs::GeometryModel implemented with OpenCASCADE: loads a STEP, IGES or BREP file and answers the
// smoother's evaluation, containment and projection queries from per-entity caches.
//
// The header is free of OCCT includes (pointer to implementation) so the VTK layer and the tests
// can use the model without OpenCASCADE's include directories.
#pragma once

#include "hcsGeometryModel.h"

#include <memory>
#include <string>

namespace hcs
{

class OCCTModel : public GeometryModel
{
public:
  /// Reads `path` by extension (case-insensitive): .step/.stp, .iges/.igs, .brep/.brp.
  /// Returns null and sets `error` for a missing or unreadable file, content that is not of the
  /// format, an unknown extension, or a shape with no vertices, edges or faces.
  static std::unique_ptr<OCCTModel> Load(const std::string& path, std::string& error);

  ~OCCTModel() override;
  OCCTModel(const OCCTModel&) = delete;
  OCCTModel& operator=(const OCCTModel&) = delete;

  // ---- hcs::GeometryModel ----
  /// Shares the (read-only) shape and rebuilds every adaptor, classifier and cache: OCCT's
  /// B-spline evaluation caches and ShapeAnalysis_Surface are mutable, so each thread needs its
  /// own.
  std::unique_ptr<GeometryModel> CloneForThread() const override;
  int NumberOfEntities(int dim) const override;
  double ModelSize() const override;
  void VertexPoint(int tag, double p[3]) const override;
  ParameterRange CurveRange(int tag) const override;
  void CurveD2(int tag, double t, double p[3], double d1[3], double d2[3]) const override;
  ParameterRange SurfaceURange(int tag) const override;
  ParameterRange SurfaceVRange(int tag) const override;
  void SurfaceD2(int tag,
    double u,
    double v,
    double p[3],
    double du[3],
    double dv[3],
    double duu[3],
    double duv[3],
    double dvv[3]) const override;
  bool SurfaceContains(int tag, double u, double v) const override;
  bool ProjectOnCurve(int tag, const double p[3], double& t, double& distance) const override;
  bool ProjectOnSurface(int tag,
    const double p[3],
    double& u,
    double& v,
    double& distance) const override;

  // ---- extra accessors ----
  /// Same as NumberOfEntities (name used in the project brief).
  int EntityCount(int dim) const { return this->NumberOfEntities(dim); }

  /// The file this model was loaded from and its format ("STEP", "IGES" or "BREP").
  const std::string& FileName() const;
  const std::string& Format() const;

  /// Axis-aligned bounding box of the whole model (BRepBndLib, without the enlargement by the
  /// shape tolerances).
  void Bounds(double min[3], double max[3]) const;

  /// Bounding box of one entity (dim 0..3); false for a bad dim/tag.
  bool EntityBounds(int dim, int tag, double min[3], double max[3]) const;

  /// True for a degenerated edge (e.g. the pole "edge" of a sphere face): it has no 3D curve,
  /// CurveD2 returns the vertex position with zero derivatives and ProjectOnCurve snaps to it.
  bool IsDegeneratedCurve(int tag) const;

  /// True when the edge is a seam of some face (appears twice in that face's boundary).
  bool IsSeamCurve(int tag) const;

  /// OCCT tolerance of the entity (BRep_Tool::Tolerance), 0 for a bad dim/tag or a solid.
  double EntityTolerance(int dim, int tag) const;

  /// True when the face covers its whole UV box (a single loop along the box sides); then
  /// SurfaceContains is a box test.
  bool HasNaturalBounds(int tag) const;

  /// Containment by the slower exact BRepClass_FaceClassifier (the fast cached classifier answers
  /// SurfaceContains); kept for tests and the classifier benchmark.
  bool SurfaceContainsExact(int tag, double u, double v) const;

  /// Projection by the slower exact BRepExtrema_DistShapeShape between the point and the face
  /// (ProjectOnSurface answers from the untrimmed surface when its foot is inside the face);
  /// kept for tests and the benchmark.
  bool ProjectOnSurfaceExact(int tag,
    const double p[3],
    double& u,
    double& v,
    double& distance) const;

  /// Writes the loaded shape as STEP, IGES or BREP (by extension). Used by the tests to produce
  /// the same model in every format.
  bool Write(const std::string& path, std::string& error) const;

private:
  OCCTModel();
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

} // namespace hcs
