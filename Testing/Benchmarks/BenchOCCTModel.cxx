// Cost of the hcs::OCCTModel queries the smoother makes per node and iteration, on three kinds
// of face side by side:
//   plane     - a planar face trimmed by a rectangle and a circular hole (the test model
//               plate_hole),
//   bspline   - a doubly curved B-spline patch trimmed by a hole (bspline_hole): its inner loop
//               is a B-spline pcurve, the case the smoother used to pay for on every trial,
//   propeller - every face of Data/propeller.step (B-spline blades fused with a hub).
// Containment is timed at random points of the face and at points 1e-7 (of the UV size) inside
// the hole loop, where a node pressed against the boundary sits; BRepClass_FaceClassifier
// (SurfaceContainsExact) is the reference cost. The target: a query on the trimmed B-spline face
// costs at most ~3x the same query on the planar face.
//
//   BenchOCCTModel --benchmark_filter=Contains
#if __has_include("hcsOCCTModel.h")
#include "../CAD/hcsCADTestModels.h"
#include "hcsOCCTModel.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace
{

struct Sample
{
  int Tag;
  double U, V;
  double P[3]; // a point 1e-3 of the model size off the face (projection queries)
};

struct Fixture
{
  std::unique_ptr<hcs::OCCTModel> Model;
  std::vector<Sample> Inside;   // random points of the trimmed faces
  std::vector<Sample> Boundary; // 1e-7 of the UV size inside the hole loop (plane, bspline)
  std::vector<Sample> Edges;    // random points of the edges (U = t)
};

void Lift(const hcs::OCCTModel& model, Sample& s)
{
  double du[3], dv[3];
  model.SurfaceD2(s.Tag, s.U, s.V, s.P, du, dv, nullptr, nullptr, nullptr);
  const double n[3] = {
    du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2], du[0] * dv[1] - du[1] * dv[0]
  };
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int k = 0; k < 3 && length > 0.0; ++k)
  {
    s.P[k] += 1e-3 * model.ModelSize() * n[k] / length;
  }
}

// Points next to the hole of face 1: along a ray in UV from the hole's centre (outside the face)
// outwards, the crossing into the face by bisection with the exact classifier, moved 1e-7 of the
// UV size inside.
void AddHoleBoundary(Fixture& f, double uc, double vc)
{
  const hcs::OCCTModel& model = *f.Model;
  const hcs::ParameterRange ru = model.SurfaceURange(1), rv = model.SurfaceVRange(1);
  const double scale = std::hypot(ru.Max - ru.Min, rv.Max - rv.Min);
  for (int k = 0; k < 64; ++k)
  {
    const double angle = 2.0 * M_PI * (k + 0.5) / 64;
    const double du = std::cos(angle), dv = std::sin(angle);
    double out = 0.0, in = 0.45 * scale;
    if (!model.SurfaceContainsExact(1, uc + in * du, vc + in * dv))
    {
      continue;
    }
    for (int i = 0; i < 60; ++i)
    {
      const double mid = 0.5 * (out + in);
      (model.SurfaceContainsExact(1, uc + mid * du, vc + mid * dv) ? in : out) = mid;
    }
    Sample s{ 1, uc + (in + 1e-7 * scale) * du, vc + (in + 1e-7 * scale) * dv, { 0, 0, 0 } };
    Lift(model, s);
    f.Boundary.push_back(s);
  }
}

std::unique_ptr<Fixture> Make(const std::string& kind)
{
  auto f = std::make_unique<Fixture>();
  std::string error;
  const std::string path = kind == "plane"     ? hcs_test::ModelFile("plate_hole", "step")
                           : kind == "bspline" ? hcs_test::ModelFile("bspline_hole", "step")
                                               : std::string(HCS_DATA_DIR) + "/propeller.step";
  f->Model = hcs::OCCTModel::Load(path, error);
  if (!f->Model)
  {
    return f;
  }
  const hcs::OCCTModel& model = *f->Model;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; f->Inside.size() < 1024 && i < 100000; ++i)
  {
    Sample s;
    s.Tag = 1 + i % model.NumberOfEntities(2);
    const hcs::ParameterRange ru = model.SurfaceURange(s.Tag), rv = model.SurfaceVRange(s.Tag);
    s.U = ru.Min + unit(rng) * (ru.Max - ru.Min);
    s.V = rv.Min + unit(rng) * (rv.Max - rv.Min);
    if (model.SurfaceContainsExact(s.Tag, s.U, s.V))
    {
      Lift(model, s);
      f->Inside.push_back(s);
    }
  }
  for (int i = 0; i < 1024; ++i)
  {
    Sample e;
    e.Tag = 1 + i % model.NumberOfEntities(1);
    const hcs::ParameterRange r = model.CurveRange(e.Tag);
    e.U = r.Min + unit(rng) * (r.Max - r.Min);
    e.V = 0;
    model.CurveD2(e.Tag, e.U, e.P, nullptr, nullptr);
    f->Edges.push_back(e);
  }
  if (kind != "propeller")
  {
    // The UV centre of the hole. The plate's UV are its plane coordinates and its UV box is
    // centred on the hole (5, 5). The patch is a graph over (x, y) with u ~ x / 4, v ~ y / 3
    // (control net over [0,4] x [0,3]); Newton on the xy position finds the foot of the hole's
    // axis (x, y) = (2.1, 1.4).
    const hcs::ParameterRange ru = model.SurfaceURange(1), rv = model.SurfaceVRange(1);
    double uc = 0.5 * (ru.Min + ru.Max), vc = 0.5 * (rv.Min + rv.Max);
    if (kind == "bspline")
    {
      uc = ru.Min + (ru.Max - ru.Min) * 2.1 / 4.0;
      vc = rv.Min + (rv.Max - rv.Min) * 1.4 / 3.0;
      for (int it = 0; it < 20; ++it)
      {
        double p[3], su[3], sv[3];
        model.SurfaceD2(1, uc, vc, p, su, sv, nullptr, nullptr, nullptr);
        const double rx = 2.1 - p[0], ry = 1.4 - p[1];
        const double det = su[0] * sv[1] - su[1] * sv[0];
        uc += (rx * sv[1] - ry * sv[0]) / det;
        vc += (su[0] * ry - su[1] * rx) / det;
      }
    }
    AddHoleBoundary(*f, uc, vc);
  }
  return f;
}

Fixture& Get(const std::string& kind)
{
  static std::map<std::string, std::unique_ptr<Fixture>> fixtures;
  auto& f = fixtures[kind];
  if (!f)
  {
    f = Make(kind);
  }
  return *f;
}

template<typename F>
void Run(benchmark::State& state, const Fixture& f, const std::vector<Sample>& samples, F&& call)
{
  if (!f.Model || samples.empty())
  {
    state.SkipWithError("model not loadable or no samples");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state)
  {
    call(*f.Model, samples[i++ % samples.size()]);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_SurfaceD2(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  Run(state,
    f,
    f.Inside,
    [](const hcs::OCCTModel& m, const Sample& s)
    {
      double p[3], du[3], dv[3], duu[3], duv[3], dvv[3];
      m.SurfaceD2(s.Tag, s.U, s.V, p, du, dv, duu, duv, dvv);
      benchmark::DoNotOptimize(p[0] + du[0] + dvv[0]);
    });
}

void BM_SurfaceContains(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  Run(state,
    f,
    f.Inside,
    [](const hcs::OCCTModel& m, const Sample& s)
    { benchmark::DoNotOptimize(m.SurfaceContains(s.Tag, s.U, s.V)); });
}

void BM_SurfaceContainsNearBoundary(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  Run(state,
    f,
    f.Boundary,
    [](const hcs::OCCTModel& m, const Sample& s)
    { benchmark::DoNotOptimize(m.SurfaceContains(s.Tag, s.U, s.V)); });
}

void BM_SurfaceContainsExact(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  Run(state,
    f,
    f.Inside,
    [](const hcs::OCCTModel& m, const Sample& s)
    { benchmark::DoNotOptimize(m.SurfaceContainsExact(s.Tag, s.U, s.V)); });
}

void BM_ProjectOnSurface(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  Run(state,
    f,
    f.Inside,
    [](const hcs::OCCTModel& m, const Sample& s)
    {
      double u = 0, v = 0, d = 0;
      benchmark::DoNotOptimize(m.ProjectOnSurface(s.Tag, s.P, u, v, d));
    });
}

void BM_CurveD2(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  Run(state,
    f,
    f.Edges,
    [](const hcs::OCCTModel& m, const Sample& s)
    {
      double p[3], d1[3], d2[3];
      m.CurveD2(s.Tag, s.U, p, d1, d2);
      benchmark::DoNotOptimize(p[0] + d1[0] + d2[0]);
    });
}

void BM_ProjectOnCurve(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  Run(state,
    f,
    f.Edges,
    [](const hcs::OCCTModel& m, const Sample& s)
    {
      double t = 0, d = 0;
      benchmark::DoNotOptimize(m.ProjectOnCurve(s.Tag, s.P, t, d));
    });
}

void BM_CloneForThread(benchmark::State& state, const std::string& kind)
{
  const Fixture& f = Get(kind);
  if (!f.Model)
  {
    state.SkipWithError("model not loadable");
    return;
  }
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(f.Model->CloneForThread());
  }
}

} // namespace

#define HCS_FACE_KINDS(bench)                                                                      \
  BENCHMARK_CAPTURE(bench, plane, std::string("plane"));                                           \
  BENCHMARK_CAPTURE(bench, bspline, std::string("bspline"));                                       \
  BENCHMARK_CAPTURE(bench, propeller, std::string("propeller"))

HCS_FACE_KINDS(BM_SurfaceD2);
HCS_FACE_KINDS(BM_SurfaceContains);
BENCHMARK_CAPTURE(BM_SurfaceContainsNearBoundary, plane, std::string("plane"));
BENCHMARK_CAPTURE(BM_SurfaceContainsNearBoundary, bspline, std::string("bspline"));
HCS_FACE_KINDS(BM_SurfaceContainsExact);
HCS_FACE_KINDS(BM_ProjectOnSurface);
HCS_FACE_KINDS(BM_CurveD2);
HCS_FACE_KINDS(BM_ProjectOnCurve);
HCS_FACE_KINDS(BM_CloneForThread);
BENCHMARK_MAIN();

#else
// Core-only build: no OpenCASCADE model to measure.
int main()
{
  return 0;
}
#endif
