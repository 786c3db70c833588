#include "hcsFaceClassifier.h"

#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <Geom2dAdaptor_Curve.hxx>
#include <Geom2d_Curve.hxx>
#include <GeomAbs_Shape.hxx>
#include <Precision.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec2d.hxx>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

// Geom2d curves evaluate without mutable caches (those live in adaptors), so one pcurve can be
// evaluated by the per-thread clones of a model at the same time.
struct FaceClassifier::Pcurve
{
  Handle(Geom2d_Curve) Curve;
  double First = 0.0, Last = 0.0;
  double Direction = 1.0; // +1 when the loop runs along increasing t (a FORWARD edge)
};

namespace
{

double SegmentDistance(double u, double v, double u0, double v0, double u1, double v1)
{
  const double du = u1 - u0, dv = v1 - v0;
  const double length2 = du * du + dv * dv;
  double s = length2 > 0.0 ? ((u - u0) * du + (v - v0) * dv) / length2 : 0.0;
  s = std::min(1.0, std::max(0.0, s));
  return std::hypot(u - (u0 + s * du), v - (v0 + s * dv));
}

double SegmentFraction(double u, double v, double u0, double v0, double u1, double v1)
{
  const double du = u1 - u0, dv = v1 - v0;
  const double length2 = du * du + dv * dv;
  const double s = length2 > 0.0 ? ((u - u0) * du + (v - v0) * dv) / length2 : 0.0;
  return std::min(1.0, std::max(0.0, s));
}

struct PolylinePoint
{
  double U, V, T, Error;
};

// One pcurve as a polyline whose every segment stays within `target` of the curve piece it
// replaces (measured at the piece's quarter points; the recorded bound is twice the measured
// deviation). Pieces start at the curve's continuity intervals (the knot spans of a B-spline,
// where it is a polynomial) split in four, so a wiggle inside a span cannot hide between samples.
class PcurveSampler
{
public:
  PcurveSampler(const Geom2dAdaptor_Curve& curve, double target)
    : Curve(curve)
    , Target(target)
  {
  }

  // Appends the points from t0 to t1 (t0 included, t1 excluded), each with the error bound of
  // the segment it starts.
  void Sample(double t0, double t1, std::vector<PolylinePoint>& out) const
  {
    const int intervals = this->Curve.NbIntervals(GeomAbs_CN);
    TColStd_Array1OfReal breaks(1, intervals + 1);
    this->Curve.Intervals(breaks, GeomAbs_CN);
    std::vector<double> knots{ std::min(t0, t1), std::max(t0, t1) };
    for (int i = 1; i <= intervals + 1; ++i)
    {
      if (breaks(i) > knots[0] && breaks(i) < knots[1])
      {
        knots.push_back(breaks(i));
      }
    }
    std::sort(knots.begin(), knots.end());
    if (t0 > t1)
    {
      std::reverse(knots.begin(), knots.end());
    }
    const int pieces = this->Curve.GetType() == GeomAbs_Line ? 1 : 4;
    for (std::size_t k = 0; k + 1 < knots.size(); ++k)
    {
      for (int p = 0; p < pieces; ++p)
      {
        const double a = knots[k] + (knots[k + 1] - knots[k]) * p / pieces;
        const double b = knots[k] + (knots[k + 1] - knots[k]) * (p + 1) / pieces;
        this->Refine(a, this->Curve.Value(a), b, this->Curve.Value(b), 0, out);
      }
    }
  }

private:
  void Refine(double a,
    const gp_Pnt2d& pa,
    double b,
    const gp_Pnt2d& pb,
    int depth,
    std::vector<PolylinePoint>& out) const
  {
    gp_Pnt2d q[3];
    double deviation = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      q[k] = this->Curve.Value(a + (b - a) * (k + 1) / 4.0);
      deviation =
        std::max(deviation, SegmentDistance(q[k].X(), q[k].Y(), pa.X(), pa.Y(), pb.X(), pb.Y()));
    }
    if (deviation > this->Target && depth < 14)
    {
      const double m = 0.5 * (a + b);
      this->Refine(a, pa, m, q[1], depth + 1, out);
      this->Refine(m, q[1], b, pb, depth + 1, out);
      return;
    }
    out.push_back({ pa.X(), pa.Y(), a, 2.0 * deviation });
  }

  const Geom2dAdaptor_Curve& Curve;
  double Target;
};

// Coarse UV box of a face from its pcurves (ends and middle of every edge): the scale of the
// sampling target.
bool CoarseUVBox(const TopoDS_Face& face, double box[4])
{
  box[0] = box[2] = std::numeric_limits<double>::infinity();
  box[1] = box[3] = -std::numeric_limits<double>::infinity();
  for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next())
  {
    double first = 0.0, last = 0.0;
    Handle(Geom2d_Curve) pcurve =
      BRep_Tool::CurveOnSurface(TopoDS::Edge(e.Current()), face, first, last);
    if (pcurve.IsNull())
    {
      return false;
    }
    for (double t : { first, 0.5 * (first + last), last })
    {
      const gp_Pnt2d p = pcurve->Value(t);
      box[0] = std::min(box[0], p.X());
      box[1] = std::max(box[1], p.X());
      box[2] = std::min(box[2], p.Y());
      box[3] = std::max(box[3], p.Y());
    }
  }
  return box[0] <= box[1] && box[2] <= box[3];
}

} // namespace

FaceClassifier::FaceClassifier() = default;
FaceClassifier::~FaceClassifier() = default;

bool FaceClassifier::Build(const TopoDS_Face& given)
{
  this->Segments.clear();
  this->Pcurves.clear();
  this->LoopSide.clear();
  // As OCCT's classifiers do: the UV domain is that of the forward face, whose material lies on
  // the left of its edges' pcurves run in the edges' orientation.
  const TopoDS_Face face = TopoDS::Face(given.Oriented(TopAbs_FORWARD));
  // On the boundary within parametric confusion: the tolerance BRepClass_FaceClassifier is
  // given in SurfaceContainsExact, and OCCTModel gave BRepTopAdaptor_FClass2d before.
  const double tolerance = Precision::PConfusion();
  this->Tolerance = tolerance;
  double box[4];
  if (!CoarseUVBox(face, box))
  {
    return false;
  }
  const double diagonal = std::hypot(box[1] - box[0], box[3] - box[2]);
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
  {
    return false;
  }
  const double target = 1e-5 * diagonal;
  // Gaps between consecutive pcurves larger than this mean the loop is not closed in UV (a
  // pcurve shifted by a period, a missing edge): the polygon would be wrong, not just coarse.
  const double maximumGap = 1e-4 * diagonal + tolerance;
  for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next())
  {
    const TopoDS_Wire& wire = TopoDS::Wire(w.Current());
    int edges = 0;
    for (TopExp_Explorer e(wire, TopAbs_EDGE); e.More(); e.Next())
    {
      const TopAbs_Orientation o = e.Current().Orientation();
      edges += (o == TopAbs_FORWARD || o == TopAbs_REVERSED) ? 1 : 0;
    }
    std::vector<Sample> samples;
    std::vector<int> curves;
    gp_Pnt2d loopStart, previousEnd;
    int explored = 0;
    for (BRepTools_WireExplorer e(wire, face); e.More(); e.Next())
    {
      const TopoDS_Edge& edge = e.Current();
      const TopAbs_Orientation o = edge.Orientation();
      if (o != TopAbs_FORWARD && o != TopAbs_REVERSED)
      {
        continue;
      }
      Pcurve pcurve;
      pcurve.Curve = BRep_Tool::CurveOnSurface(edge, face, pcurve.First, pcurve.Last);
      if (pcurve.Curve.IsNull())
      {
        return false;
      }
      pcurve.Direction = o == TopAbs_REVERSED ? -1.0 : 1.0;
      const Geom2dAdaptor_Curve curve(pcurve.Curve, pcurve.First, pcurve.Last);
      const double t0 = o == TopAbs_REVERSED ? pcurve.Last : pcurve.First;
      const double t1 = o == TopAbs_REVERSED ? pcurve.First : pcurve.Last;
      const gp_Pnt2d start = curve.Value(t0);
      if (explored == 0)
      {
        loopStart = start;
      }
      else
      {
        const double gap = start.Distance(previousEnd);
        if (gap > maximumGap)
        {
          return false;
        }
        samples.back().Error = gap;
      }
      std::vector<PolylinePoint> points;
      PcurveSampler(curve, target).Sample(t0, t1, points);
      for (const PolylinePoint& p : points)
      {
        samples.push_back({ p.U, p.V, p.T, p.Error });
        curves.push_back(static_cast<int>(this->Pcurves.size()));
      }
      // The pcurve's end point starts the bridge to the next pcurve's start (or, for the last
      // edge, back to the loop's start); the bridge's error is the gap it spans.
      previousEnd = curve.Value(t1);
      samples.push_back({ previousEnd.X(), previousEnd.Y(), t1, 0.0 });
      curves.push_back(static_cast<int>(this->Pcurves.size()));
      this->Pcurves.push_back(pcurve);
      ++explored;
    }
    if (explored != edges || explored == 0)
    {
      return false;
    }
    const double gap = loopStart.Distance(previousEnd);
    if (gap > maximumGap)
    {
      return false;
    }
    samples.back().Error = gap;
    this->AddLoop(samples, curves);
  }
  if (this->Segments.empty())
  {
    return false;
  }
  this->BuildGrid();
  this->CheckLoopSides();
  return true;
}

void FaceClassifier::AddLoop(const std::vector<Sample>& samples, const std::vector<int>& curves)
{
  // Sample k joins sample k + 1 with samples[k].Error; the last joins the first. The parameters
  // of a segment are those of its first sample's pcurve (a bridge to the next pcurve's start
  // keeps the previous pcurve: a Newton start, nothing more).
  const std::size_t n = samples.size();
  const int loop = static_cast<int>(this->LoopSide.size());
  this->LoopSide.push_back(0);
  const double roundoff = 1e-12;
  for (std::size_t k = 0; k < n; ++k)
  {
    const Sample& a = samples[k];
    const Sample& b = samples[(k + 1) % n];
    Segment s;
    s.U0 = a.U;
    s.V0 = a.V;
    s.U1 = b.U;
    s.V1 = b.V;
    s.Curve = curves[k];
    s.T0 = a.T;
    s.T1 = curves[(k + 1) % n] == curves[k] ? b.T : a.T;
    s.Loop = loop;
    const double scale = std::max({ std::abs(s.U0), std::abs(s.V0), 1.0 });
    s.Band = a.Error + this->Tolerance + roundoff * scale;
    this->Segments.push_back(s);
  }
}

int FaceClassifier::Column(double u) const
{
  const int c = static_cast<int>(std::floor((u - this->UMin) / this->CellU));
  return std::min(this->Cells - 1, std::max(0, c));
}

int FaceClassifier::Row(double v) const
{
  const int r = static_cast<int>(std::floor((v - this->VMin) / this->CellV));
  return std::min(this->Cells - 1, std::max(0, r));
}

void FaceClassifier::BuildGrid()
{
  double umin = std::numeric_limits<double>::infinity(), vmin = umin;
  double umax = -umin, vmax = -umin;
  for (const Segment& s : this->Segments)
  {
    umin = std::min(umin, std::min(s.U0, s.U1) - s.Band);
    umax = std::max(umax, std::max(s.U0, s.U1) + s.Band);
    vmin = std::min(vmin, std::min(s.V0, s.V1) - s.Band);
    vmax = std::max(vmax, std::max(s.V0, s.V1) + s.Band);
  }
  this->Cells =
    std::min(256, std::max(4, static_cast<int>(std::sqrt(0.5 * this->Segments.size()))));
  this->UMin = umin;
  this->VMin = vmin;
  this->CellU = std::max(umax - umin, 1e-300) / this->Cells;
  this->CellV = std::max(vmax - vmin, 1e-300) / this->Cells;

  // Long segments (the straight sides of a plane face) would make every cell under their box a
  // boundary cell: split them at the cell size. The polygon, hence the band, is unchanged.
  std::vector<Segment> pieces;
  for (const Segment& s : this->Segments)
  {
    const int n = 1 + static_cast<int>(std::max(
                        std::abs(s.U1 - s.U0) / this->CellU, std::abs(s.V1 - s.V0) / this->CellV));
    for (int k = 0; k < n; ++k)
    {
      const double a = static_cast<double>(k) / n;
      const double b = static_cast<double>(k + 1) / n;
      Segment p = s;
      p.U0 = s.U0 + (s.U1 - s.U0) * a;
      p.V0 = s.V0 + (s.V1 - s.V0) * a;
      p.T0 = s.T0 + (s.T1 - s.T0) * a;
      p.U1 = k + 1 == n ? s.U1 : s.U0 + (s.U1 - s.U0) * b;
      p.V1 = k + 1 == n ? s.V1 : s.V0 + (s.V1 - s.V0) * b;
      p.T1 = k + 1 == n ? s.T1 : s.T0 + (s.T1 - s.T0) * b;
      pieces.push_back(p);
    }
  }
  this->Segments.swap(pieces);

  const int cells = this->Cells * this->Cells;
  std::vector<int> count(cells, 0);
  auto forEachCell = [this](const Segment& s, auto&& f)
  {
    const int c0 = this->Column(std::min(s.U0, s.U1) - s.Band);
    const int c1 = this->Column(std::max(s.U0, s.U1) + s.Band);
    const int r0 = this->Row(std::min(s.V0, s.V1) - s.Band);
    const int r1 = this->Row(std::max(s.V0, s.V1) + s.Band);
    for (int r = r0; r <= r1; ++r)
    {
      for (int c = c0; c <= c1; ++c)
      {
        f(r * this->Cells + c);
      }
    }
  };
  for (const Segment& s : this->Segments)
  {
    forEachCell(s, [&](int cell) { ++count[cell]; });
  }
  this->CellStart.assign(cells + 1, 0);
  for (int k = 0; k < cells; ++k)
  {
    this->CellStart[k + 1] = this->CellStart[k] + count[k];
  }
  this->CellSegments.assign(this->CellStart[cells], 0);
  std::vector<int> fill(this->CellStart.begin(), this->CellStart.end() - 1);
  for (int i = 0; i < static_cast<int>(this->Segments.size()); ++i)
  {
    forEachCell(this->Segments[i], [&](int cell) { this->CellSegments[fill[cell]++] = i; });
  }

  // State of the empty cells: the parity of the crossings to their right along the row's middle
  // line (every point of an empty cell has the same state: no boundary comes near it).
  this->State.assign(cells, Boundary);
  const double minusInfinity = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < this->Cells; ++r)
  {
    const double v = this->VMin + (r + 0.5) * this->CellV;
    int right = 0;
    for (int c = this->Cells - 1; c >= 0; --c)
    {
      const int cell = r * this->Cells + c;
      if (this->CellStart[cell] == this->CellStart[cell + 1])
      {
        this->State[cell] = (right % 2) ? InsideCell : OutsideCell;
      }
      else
      {
        right += this->CrossingsInCell(r, c, minusInfinity, v);
      }
    }
  }
}

// The side rule of OnThePcurves assumes the face lies on the left of each loop's travel. Checked
// on the polygon itself: a point a few bands to the left of a segment's middle must be inside and
// one to the right outside (or the reverse, then the loop's side is -1). A loop where no segment
// gives a clear answer keeps 0, and points near it go to the exact classifier.
void FaceClassifier::CheckLoopSides()
{
  std::vector<int> tried(this->LoopSide.size(), 0);
  for (const Segment& s : this->Segments)
  {
    if (this->LoopSide[s.Loop] != 0 || tried[s.Loop] >= 32)
    {
      continue;
    }
    ++tried[s.Loop];
    const double du = s.U1 - s.U0, dv = s.V1 - s.V0;
    const double length = std::hypot(du, dv);
    if (!(length > 8.0 * s.Band))
    {
      continue;
    }
    const double mu = 0.5 * (s.U0 + s.U1), mv = 0.5 * (s.V0 + s.V1);
    const double offset = std::min(0.25 * length, 4.0 * s.Band);
    const double nu = -dv / length * offset, nv = du / length * offset;
    const Answer left = this->Classify(mu + nu, mv + nv);
    const Answer right = this->Classify(mu - nu, mv - nv);
    if (left == Answer::Inside && right == Answer::Outside)
    {
      this->LoopSide[s.Loop] = 1;
    }
    else if (left == Answer::Outside && right == Answer::Inside)
    {
      this->LoopSide[s.Loop] = -1;
    }
  }
}

int FaceClassifier::CrossingsInCell(int row, int column, double u, double v) const
{
  // Crossings of the ray from (u, v) towards +u with the segments of one cell, counted only
  // where the crossing lies in this cell's column, so a segment listed in several cells counts
  // once. Half-open in v (a segment counts when exactly one end is at or below v), the rule that
  // counts a polygon vertex on the ray exactly once.
  const int cell = row * this->Cells + column;
  int crossings = 0;
  for (int k = this->CellStart[cell]; k < this->CellStart[cell + 1]; ++k)
  {
    const Segment& s = this->Segments[this->CellSegments[k]];
    if ((s.V0 <= v) == (s.V1 <= v))
    {
      continue;
    }
    const double x = s.U0 + (v - s.V0) * (s.U1 - s.U0) / (s.V1 - s.V0);
    if (x > u && this->Column(x) == column)
    {
      ++crossings;
    }
  }
  return crossings;
}

FaceClassifier::Answer FaceClassifier::PolygonAnswer(double u, double v, int row, int column) const
{
  int crossings = this->CrossingsInCell(row, column, u, v);
  const double minusInfinity = -std::numeric_limits<double>::infinity();
  for (int c = column + 1; c < this->Cells; ++c)
  {
    const int next = row * this->Cells + c;
    if (this->State[next] != Boundary)
    {
      const bool inside = (this->State[next] == InsideCell) != (crossings % 2 == 1);
      return inside ? Answer::Inside : Answer::Outside;
    }
    crossings += this->CrossingsInCell(row, c, minusInfinity, v);
  }
  return crossings % 2 == 1 ? Answer::Inside : Answer::Outside;
}

FaceClassifier::Answer FaceClassifier::Classify(double u, double v) const
{
  if (this->Cells == 0 || !std::isfinite(u) || !std::isfinite(v))
  {
    return Answer::Uncertain;
  }
  if (u < this->UMin || v < this->VMin || u > this->UMin + this->Cells * this->CellU ||
      v > this->VMin + this->Cells * this->CellV)
  {
    return Answer::Outside; // beyond every segment's band: outside every loop
  }
  const int row = this->Row(v);
  const int column = this->Column(u);
  const int cell = row * this->Cells + column;
  if (this->State[cell] != Boundary)
  {
    return this->State[cell] == InsideCell ? Answer::Inside : Answer::Outside;
  }
  for (int k = this->CellStart[cell]; k < this->CellStart[cell + 1]; ++k)
  {
    const Segment& s = this->Segments[this->CellSegments[k]];
    if (SegmentDistance(u, v, s.U0, s.V0, s.U1, s.V1) <= s.Band)
    {
      return this->OnThePcurves(u, v, row, column);
    }
  }
  return this->PolygonAnswer(u, v, row, column);
}

namespace
{

// Nearest point of a pcurve to (u,v) by Newton on the squared distance, from `t`, kept inside
// [first, last]. Returns false when the iteration did not settle on a perpendicular foot or an end.
bool NearestOnPcurve(const Geom2d_Curve& curve,
  double first,
  double last,
  double u,
  double v,
  double& t,
  double& distance)
{
  const gp_Pnt2d target(u, v);
  const double span = last - first;
  for (int iteration = 0; iteration < 32; ++iteration)
  {
    gp_Pnt2d p;
    gp_Vec2d d1, d2;
    curve.D2(t, p, d1, d2);
    const gp_Vec2d r(target, p);
    const double g = d1.Dot(r);
    const double h = d1.SquareMagnitude() + d2.Dot(r);
    double step = h > 0.0 ? -g / h : -g / std::max(d1.SquareMagnitude(), 1e-300);
    step = std::max(-0.25 * span, std::min(0.25 * span, step));
    const double next = std::min(last, std::max(first, t + step));
    const bool settled = std::abs(next - t) <= 1e-13 * std::max(span, std::abs(t));
    t = next;
    if (settled)
    {
      distance = target.Distance(curve.Value(t));
      return true;
    }
  }
  return false;
}

} // namespace

FaceClassifier::Answer FaceClassifier::OnThePcurves(double u, double v, int row, int column) const
{
  // Candidates: the segments of the 3 x 3 cells around the point that come about as close as the
  // nearest one (the exact nearest boundary point lies within a band of one of them).
  struct Candidate
  {
    double Distance;
    int Segment;
  };
  std::vector<Candidate> candidates;
  double nearest = std::numeric_limits<double>::infinity();
  double widest = 0.0;
  for (int r = std::max(0, row - 1); r <= std::min(this->Cells - 1, row + 1); ++r)
  {
    for (int c = std::max(0, column - 1); c <= std::min(this->Cells - 1, column + 1); ++c)
    {
      const int cell = r * this->Cells + c;
      for (int k = this->CellStart[cell]; k < this->CellStart[cell + 1]; ++k)
      {
        const int index = this->CellSegments[k];
        const Segment& s = this->Segments[index];
        const double d = SegmentDistance(u, v, s.U0, s.V0, s.U1, s.V1);
        nearest = std::min(nearest, d);
        widest = std::max(widest, s.Band);
        candidates.push_back({ d, index });
      }
    }
  }
  std::sort(candidates.begin(),
    candidates.end(),
    [](const Candidate& a, const Candidate& b)
    { return a.Distance < b.Distance || (a.Distance == b.Distance && a.Segment < b.Segment); });
  candidates.erase(std::unique(candidates.begin(),
                     candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.Segment == b.Segment; }),
    candidates.end());

  double best = std::numeric_limits<double>::infinity();
  double bestT = 0.0;
  int bestSegment = -1;
  int tried = 0;
  for (const Candidate& candidate : candidates)
  {
    if (candidate.Distance > nearest + 2.0 * widest || tried == 8)
    {
      break;
    }
    ++tried;
    const Segment& s = this->Segments[candidate.Segment];
    const Pcurve& pcurve = this->Pcurves[s.Curve];
    double t = s.T0 + (s.T1 - s.T0) * SegmentFraction(u, v, s.U0, s.V0, s.U1, s.V1);
    double distance = 0.0;
    if (!NearestOnPcurve(*pcurve.Curve, pcurve.First, pcurve.Last, u, v, t, distance))
    {
      return Answer::Uncertain;
    }
    if (distance < best)
    {
      best = distance;
      bestT = t;
      bestSegment = candidate.Segment;
    }
  }
  if (bestSegment < 0)
  {
    return Answer::Uncertain;
  }
  if (best <= this->Tolerance)
  {
    return Answer::Inside; // on the boundary
  }
  const Segment& s = this->Segments[bestSegment];
  const Pcurve& pcurve = this->Pcurves[s.Curve];
  const double span = pcurve.Last - pcurve.First;
  const signed char side = this->LoopSide[s.Loop];
  if (side == 0 || bestT <= pcurve.First + 1e-9 * span || bestT >= pcurve.Last - 1e-9 * span)
  {
    return Answer::Uncertain; // a corner, or a loop of unknown side
  }
  gp_Pnt2d foot;
  gp_Vec2d tangent;
  pcurve.Curve->D1(bestT, foot, tangent);
  tangent *= pcurve.Direction;
  const gp_Vec2d offset(foot, gp_Pnt2d(u, v));
  const double cross = tangent.Crossed(offset);
  // A foot that is not perpendicular (Newton stopped short) or a vanishing tangent says nothing.
  if (!(std::abs(cross) > 1e-3 * tangent.Magnitude() * offset.Magnitude()))
  {
    return Answer::Uncertain;
  }
  return (cross > 0.0) == (side > 0) ? Answer::Inside : Answer::Outside;
}

} // namespace hcs
