// Point-in-trimmed-face test in a face's (u,v) plane, built once per face and then answered in
// O(1) for almost every point.
//
// OCCT's BRepTopAdaptor_FClass2d approximates the trimming loops by a coarse polygon and hands
// every point within that polygon's chord error (plus the edges' tolerances) to the exact
// BRepClass_FaceClassifier, which re-intersects the pcurves and, on a plane, re-projects every
// edge onto the plane on each call. On faces bounded by B-spline curves the chord error is a
// sizeable part of an element, so the nodes next to the boundary - a smoother's daily business -
// take the exact path on every trial (hundreds of microseconds).
//
// This classifier samples the pcurves finely (chord error below ~1e-5 of the face's UV size),
// records a bound on each segment's chord error and bins the segments in a uniform grid. A point
// farther than its nearby segments' error bounds (plus the UV tolerance) from the polygon has the
// polygon's answer, which is then the exact answer (even-odd crossing count along +u, walked only
// up to the first grid cell whose state is known). A point inside that thin band - a node pressed
// against the boundary - is resolved on the exact pcurves: Newton finds its nearest boundary
// point, and the side of the pcurve it lies on (the face is on the left of its oriented edges,
// checked per loop against the polygon) is the answer. Only what that cannot settle (the nearest
// point is a corner, a loop whose side could not be checked) is Uncertain: the caller asks the
// exact classifier.
#pragma once

#include <cstddef>
#include <vector>

class TopoDS_Face;

namespace hcs
{

class FaceClassifier
{
public:
  enum class Answer
  {
    Inside,
    Outside,
    Uncertain
  };

  /// Builds the polygon from the face's pcurves. Points within parametric confusion
  /// (Precision::PConfusion) of a pcurve are on the boundary, which counts as inside. Returns false
  /// when a trimming loop cannot be closed in UV (pcurves missing, wire explorer and edge count
  /// disagree, gaps): then the classifier must not be used.
  bool Build(const TopoDS_Face& face);

  /// Inside (boundary included) or Outside; Uncertain only where the nearest boundary point is a
  /// corner of the loops (or a loop's side could not be checked): ask the exact classifier.
  Answer Classify(double u, double v) const;

  /// Number of polygon segments (for tests and benchmarks).
  std::size_t NumberOfSegments() const { return this->Segments.size(); }

  FaceClassifier();
  ~FaceClassifier();
  FaceClassifier(const FaceClassifier&) = delete;
  FaceClassifier& operator=(const FaceClassifier&) = delete;

private:
  struct Pcurve; // an edge's pcurve and range (defined in the .cxx: it holds an OCCT handle)
  struct Segment
  {
    double U0, V0, U1, V1;
    double Band;   // chord error bound + tolerance: closer points are resolved on the pcurve
    double T0, T1; // pcurve parameters of the ends (approximate on bridges)
    int Curve;     // index in Pcurves
    int Loop;      // index in LoopSide
  };
  enum CellState : signed char
  {
    Boundary = -1,
    OutsideCell = 0,
    InsideCell = 1
  };
  struct Sample
  {
    double U, V, T, Error; // a polyline point, its parameter, the error of the segment it starts
  };
  void AddLoop(const std::vector<Sample>& samples, const std::vector<int>& curves);
  void BuildGrid();
  void CheckLoopSides();
  int Column(double u) const;
  int Row(double v) const;
  int CrossingsInCell(int row, int column, double u, double v) const;
  Answer PolygonAnswer(double u, double v, int row, int column) const;
  Answer OnThePcurves(double u, double v, int row, int column) const;

  std::vector<Pcurve> Pcurves;
  std::vector<signed char> LoopSide; // +1: face on the left of travel, -1: right, 0: unknown
  std::vector<Segment> Segments;
  double Tolerance = 0.0;
  // Grid over the segments' (band-inflated) bounding box: Cells x Cells, row-major in v.
  int Cells = 0;
  double UMin = 0.0, VMin = 0.0, CellU = 1.0, CellV = 1.0;
  std::vector<signed char> State; // per cell: Boundary, or the certain state of an empty cell
  std::vector<int> CellStart;     // CSR offsets into CellSegments (size Cells^2 + 1)
  std::vector<int> CellSegments;  // segment indices whose inflated box meets the cell
};

} // namespace hcs
