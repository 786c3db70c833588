// Cost of the hcs::OCCTModel queries the smoother makes per node and iteration, on
// Data/propeller.step (B-spline blades, cylindrical hub): evaluation with second derivatives,
// containment (cached FClass2d against BRepClass_FaceClassifier), projection.
#if __has_include("hcsOCCTModel.h")
#include "hcsOCCTModel.h"

#include <benchmark/benchmark.h>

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
  double P[3];
};

struct Fixture
{
  std::unique_ptr<hcs::OCCTModel> Model;
  std::vector<Sample> Faces, Edges;
  Fixture()
  {
    std::string error;
    this->Model = hcs::OCCTModel::Load(std::string(HCS_DATA_DIR) + "/propeller.step", error);
    if (!this->Model)
    {
      return;
    }
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> unit(0.05, 0.95);
    for (int i = 0; i < 1024; ++i)
    {
      Sample s;
      s.Tag = 1 + i % this->Model->NumberOfEntities(2);
      const hcs::ParameterRange ru = this->Model->SurfaceURange(s.Tag);
      const hcs::ParameterRange rv = this->Model->SurfaceVRange(s.Tag);
      s.U = ru.Min + unit(rng) * (ru.Max - ru.Min);
      s.V = rv.Min + unit(rng) * (rv.Max - rv.Min);
      this->Model->SurfaceD2(s.Tag, s.U, s.V, s.P, nullptr, nullptr, nullptr, nullptr, nullptr);
      this->Faces.push_back(s);
      Sample e;
      e.Tag = 1 + i % this->Model->NumberOfEntities(1);
      const hcs::ParameterRange r = this->Model->CurveRange(e.Tag);
      e.U = r.Min + unit(rng) * (r.Max - r.Min);
      e.V = 0;
      this->Model->CurveD2(e.Tag, e.U, e.P, nullptr, nullptr);
      this->Edges.push_back(e);
    }
  }
};

Fixture& Get()
{
  static Fixture fixture;
  return fixture;
}

template<typename F>
void Run(benchmark::State& state, const std::vector<Sample>& samples, F&& f)
{
  if (!Get().Model)
  {
    state.SkipWithError("Data/propeller.step not loadable");
    return;
  }
  std::size_t i = 0;
  for (auto _ : state)
  {
    f(samples[i++ % samples.size()]);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_CurveD2(benchmark::State& state)
{
  Run(state,
    Get().Edges,
    [](const Sample& s)
    {
      double p[3], d1[3], d2[3];
      Get().Model->CurveD2(s.Tag, s.U, p, d1, d2);
      benchmark::DoNotOptimize(p[0] + d1[0] + d2[0]);
    });
}

void BM_SurfaceD2(benchmark::State& state)
{
  Run(state,
    Get().Faces,
    [](const Sample& s)
    {
      double p[3], du[3], dv[3], duu[3], duv[3], dvv[3];
      Get().Model->SurfaceD2(s.Tag, s.U, s.V, p, du, dv, duu, duv, dvv);
      benchmark::DoNotOptimize(p[0] + du[0] + dvv[0]);
    });
}

void BM_SurfaceContains(benchmark::State& state)
{
  Run(state,
    Get().Faces,
    [](const Sample& s)
    { benchmark::DoNotOptimize(Get().Model->SurfaceContains(s.Tag, s.U, s.V)); });
}

void BM_SurfaceContainsExact(benchmark::State& state)
{
  Run(state,
    Get().Faces,
    [](const Sample& s)
    { benchmark::DoNotOptimize(Get().Model->SurfaceContainsExact(s.Tag, s.U, s.V)); });
}

void BM_ProjectOnCurve(benchmark::State& state)
{
  Run(state,
    Get().Edges,
    [](const Sample& s)
    {
      double t = 0, d = 0;
      benchmark::DoNotOptimize(Get().Model->ProjectOnCurve(s.Tag, s.P, t, d));
    });
}

void BM_ProjectOnSurface(benchmark::State& state)
{
  Run(state,
    Get().Faces,
    [](const Sample& s)
    {
      double u = 0, v = 0, d = 0;
      benchmark::DoNotOptimize(Get().Model->ProjectOnSurface(s.Tag, s.P, u, v, d));
    });
}

} // namespace

BENCHMARK(BM_CurveD2);
BENCHMARK(BM_SurfaceD2);
BENCHMARK(BM_SurfaceContains);
BENCHMARK(BM_SurfaceContainsExact);
BENCHMARK(BM_ProjectOnCurve);
BENCHMARK(BM_ProjectOnSurface);
BENCHMARK_MAIN();

#else
// Core-only build: no OpenCASCADE model to measure.
int main()
{
  return 0;
}
#endif
