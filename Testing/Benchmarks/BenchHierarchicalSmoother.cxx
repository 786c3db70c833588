// Wall time of Algorithm 1 on generated meshes of the unit cube with every non-vertex node
// randomised on its CAD entity (the paper's "randomized" experiment on a closed-form model):
// structured hexahedra and Kuhn tetrahedra. Reports sweeps, node visits per second and the
// quality before and after.
//
// With OpenCASCADE: the cost of a surface-node visit on trimmed B-spline faces against planar
// faces (BM_SurfaceVisitsPlanarVsBSpline), on two thin tetrahedral plates of the same size with
// the same hole, one flat, one whose top and bottom are a doubly curved B-spline patch; and the
// cost of a visit per sweep on the tangled lofted hex block of issue 8 (BM_LoftBlock).
//
//   BenchHierarchicalSmoother --benchmark_filter=Hex
#include "../Core/TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"

#include <benchmark/benchmark.h>

#if __has_include("hcsOCCTModel.h")
#include "../CAD/hcsCADTestMeshes.h"
#include "../CAD/hcsCADTestModels.h"
#include "hcsOCCTModel.h"

#include <map>
#endif

namespace
{

void SmoothRandomizedCube(benchmark::State& state, bool tetrahedra)
{
  const int n = static_cast<int>(state.range(0));
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, tetrahedra);
  hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 1);
  const hcs::HierarchicalSmoother smoother(&model, hcs::SmootherOptions{});
  hcs::SmootherResult result;
  long long visits = 0;
  double seconds = 0.0;
  for (auto _ : state)
  {
    state.PauseTiming();
    hcs::SmoothingMesh mesh = input;
    state.ResumeTiming();
    result = smoother.Run(mesh);
    benchmark::DoNotOptimize(mesh.Points.data());
    for (const hcs::SweepRecord& record : result.History)
    {
      visits += record.NodeVisits;
    }
    seconds += result.History.back().Seconds;
  }
  state.counters["cells"] = static_cast<double>(input.NumberOfCells());
  state.counters["nodes"] = static_cast<double>(input.NumberOfNodes());
  state.counters["sweeps"] = static_cast<double>(result.History.size() - 1);
  state.counters["visits_per_s"] = seconds > 0.0 ? static_cast<double>(visits) / seconds : 0.0;
  state.counters["inverted_in"] = static_cast<double>(result.History.front().InvertedCount);
  state.counters["inverted_out"] = static_cast<double>(result.History.back().InvertedCount);
  state.counters["q_mean_in"] = result.History.front().MeanQuality;
  state.counters["q_min_out"] = result.History.back().MinimumQuality;
  state.counters["q_mean_out"] = result.History.back().MeanQuality;
  state.counters["converged"] = result.Converged ? 1.0 : 0.0;
}

void BM_SmoothRandomizedHexCube(benchmark::State& state)
{
  SmoothRandomizedCube(state, false);
}
void BM_SmoothRandomizedTetCube(benchmark::State& state)
{
  SmoothRandomizedCube(state, true);
}

// One sweep over an already optimal mesh: the cost of a visit when nothing needs to move
// (derivatives plus the line-search trial that fails to improve).
void BM_SweepOfOptimalHexCube(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  hcs::SmootherOptions options;
  options.MaximumSweeps = 1;
  const hcs::HierarchicalSmoother smoother(&model, options);
  long long visits = 0;
  for (auto _ : state)
  {
    const hcs::SmootherResult result = smoother.Run(mesh);
    visits += result.History.back().NodeVisits;
  }
  state.counters["visits_per_s"] =
    benchmark::Counter(static_cast<double>(visits), benchmark::Counter::kIsRate);
}

#if __has_include("hcsOCCTModel.h")
// The volume mesh gmsh holds (linear tetrahedra and hexahedra: gmsh's node order is VTK's) with
// the nodes' CAD classification.
hcs::SmoothingMesh CurrentGmshMesh()
{
  const hcs_test::ClassifiedNodes nodes = hcs_test::NodesOfCurrentMesh();
  // NodesOfCurrentMesh walks the entities in gmsh's order; the same walk numbers the tags.
  std::map<std::size_t, long long> index;
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  long long next = 0;
  for (const auto& entity : entities)
  {
    std::vector<std::size_t> entityTags;
    std::vector<double> c, q;
    gmsh::model::mesh::getNodes(entityTags, c, q, entity.first, entity.second, false, false);
    for (const std::size_t tag : entityTags)
    {
      index[tag] = next++;
    }
  }
  hcs::SmoothingMesh mesh;
  mesh.Dimension = 3;
  mesh.Points = nodes.Points;
  mesh.NodeDimension = nodes.Dimension;
  mesh.NodeTag = nodes.Tag;
  mesh.NodeParameters = nodes.Parameters;
  mesh.CellOffsets.push_back(0);
  for (const auto& type : { std::make_pair(4, hcs::ElementType::Tetrahedron),
         std::make_pair(5, hcs::ElementType::Hexahedron) })
  {
    const std::size_t count = type.first == 4 ? 4 : 8;
    std::vector<std::size_t> elementTags, elementNodes;
    gmsh::model::mesh::getElementsByType(type.first, elementTags, elementNodes);
    for (std::size_t e = 0; e < elementTags.size(); ++e)
    {
      for (std::size_t k = 0; k < count; ++k)
      {
        mesh.CellConnectivity.push_back(index.at(elementNodes[count * e + k]));
      }
      mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
      mesh.CellTypes.push_back(type.second);
    }
  }
  return mesh;
}

// A 4 x 3 plate, 0.3 thick, with a vertical hole of radius 0.6, meshed with tetrahedra of size
// 0.15 through its STEP file (so the mesh's entity tags are the OCCT numbering). "flat": planar
// top and bottom. "bspline": the top is the B-spline patch of the "bspline" test model and the
// body its extrusion downwards, so top and bottom are trimmed B-spline faces and the sides
// surfaces of extrusion.
struct Plate
{
  std::unique_ptr<hcs::OCCTModel> Model;
  hcs::SmoothingMesh Mesh;
};

Plate MakePlate(const std::string& kind)
{
  namespace occ = gmsh::model::occ;
  hcs_test::InitializeGmsh();
  gmsh::clear();
  gmsh::model::add(kind);
  gmsh::vectorpair body;
  if (kind == "flat")
  {
    body = { { 3, occ::addBox(0, 0, -0.3, 4, 3, 0.3) } };
  }
  else
  {
    std::vector<int> points;
    for (int j = 0; j < 4; ++j)
    {
      for (int i = 0; i < 5; ++i)
      {
        points.push_back(
          occ::addPoint(i, j, 0.4 * std::sin(1.3 * i) * std::cos(0.9 * j) + 0.1 * i * j));
      }
    }
    const int patch = occ::addBSplineSurface(points, 5);
    gmsh::vectorpair controls;
    for (const int point : points)
    {
      controls.push_back({ 0, point });
    }
    occ::remove(controls);
    gmsh::vectorpair extruded;
    occ::extrude({ { 2, patch } }, 0, 0, -0.3, extruded);
    for (const auto& e : extruded)
    {
      if (e.first == 3)
      {
        body.push_back(e);
      }
    }
  }
  gmsh::vectorpair out;
  std::vector<gmsh::vectorpair> map;
  occ::cut(body, { { 3, occ::addCylinder(2.1, 1.4, -3, 0, 0, 6, 0.6) } }, out, map);
  occ::synchronize();
  const std::string step = hcs_test::OutputPath("bench_plate_" + kind + ".step");
  gmsh::write(step);
  gmsh::clear();
  gmsh::open(step);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.15);
  gmsh::option::setNumber("Mesh.MeshSizeMax", 0.15);
  gmsh::model::mesh::generate(3);

  Plate plate;
  std::string error;
  plate.Model = hcs::OCCTModel::Load(step, error);
  plate.Mesh = CurrentGmshMesh();
  gmsh::clear();
  return plate;
}

// Every surface node moved in (u,v) by up to 0.4 of the element size, kept inside its face.
void RandomizeSurfaceNodes(hcs::SmoothingMesh& mesh, const hcs::GeometryModel& model)
{
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    if (mesh.NodeDimension[static_cast<std::size_t>(n)] != 2)
    {
      continue;
    }
    const int tag = mesh.NodeTag[static_cast<std::size_t>(n)];
    double* q = mesh.NodeParameters.data() + 2 * n;
    double p[3], du[3], dv[3];
    model.SurfaceD2(tag, q[0], q[1], p, du, dv, nullptr, nullptr, nullptr);
    double step[2] = { 0.4 * 0.15 * unit(random) /
                         std::sqrt(du[0] * du[0] + du[1] * du[1] + du[2] * du[2]),
      0.4 * 0.15 * unit(random) / std::sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]) };
    for (int halving = 0; halving < 10; ++halving, step[0] *= 0.5, step[1] *= 0.5)
    {
      if (model.SurfaceContains(tag, q[0] + step[0], q[1] + step[1]))
      {
        q[0] += step[0];
        q[1] += step[1];
        break;
      }
    }
    model.SurfaceD2(
      tag, q[0], q[1], mesh.Points.data() + 3 * n, nullptr, nullptr, nullptr, nullptr, nullptr);
  }
}

// Surface nodes only (curves and interior fixed), one thread: every visit is a surface visit.
// Flat and B-spline runs alternate so that the machine's load affects both alike; the counters
// give microseconds per visit (wall time of the sweeps over their visits) and their ratio.
void BM_SurfaceVisitsPlanarVsBSpline(benchmark::State& state)
{
  static Plate flat = MakePlate("flat");
  static Plate curved = MakePlate("bspline");
  if (!flat.Model || !curved.Model)
  {
    state.SkipWithError("plate models not built");
    return;
  }
  hcs::SmootherOptions options;
  options.SmoothCurves = false;
  options.SmoothVolume = false;
  options.Threads = 1;
  options.MaximumSweeps = 20;
  struct Tally
  {
    double Seconds = 0.0;
    long long Visits = 0;
    long long Sweeps = 0;
  } tally[2];
  Plate* plates[2] = { &flat, &curved };
  for (auto _ : state)
  {
    for (int k = 0; k < 2; ++k)
    {
      hcs::SmoothingMesh mesh = plates[k]->Mesh;
      RandomizeSurfaceNodes(mesh, *plates[k]->Model);
      const hcs::HierarchicalSmoother smoother(plates[k]->Model.get(), options);
      const hcs::SmootherResult result = smoother.Run(mesh);
      // Sweep 0 is the input evaluation: the visits are in sweeps 1..n.
      tally[k].Seconds += result.History.back().Seconds - result.History.front().Seconds;
      for (const hcs::SweepRecord& record : result.History)
      {
        tally[k].Visits += record.NodeVisits;
      }
      tally[k].Sweeps += static_cast<long long>(result.History.size()) - 1;
    }
  }
  const double flatCost = 1e6 * tally[0].Seconds / std::max<long long>(1, tally[0].Visits);
  const double curvedCost = 1e6 * tally[1].Seconds / std::max<long long>(1, tally[1].Visits);
  state.counters["flat_cells"] = static_cast<double>(flat.Mesh.NumberOfCells());
  state.counters["bspline_cells"] = static_cast<double>(curved.Mesh.NumberOfCells());
  state.counters["flat_us_per_visit"] = flatCost;
  state.counters["bspline_us_per_visit"] = curvedCost;
  state.counters["ratio"] = curvedCost / flatCost;
  state.counters["flat_sweeps"] = static_cast<double>(tally[0].Sweeps) / state.iterations();
  state.counters["bspline_sweeps"] = static_cast<double>(tally[1].Sweeps) / state.iterations();
}

// The lofted block of issue 8: the "loft" test model (three four-edge sections, B-spline sides
// with an overhanging bump, planes trimmed by splines) as 13 x 4 x 2 transfinite hexahedra, some
// inverted by the bump. A full run (one thread); the counters give the microseconds per visit of
// the first and the last sweep: nodes pressed against the bump's trimming curves late in the run
// used to cost ~300 us per visit, growing over the sweeps.
void BM_LoftBlock(benchmark::State& state)
{
  static Plate loft;
  if (!loft.Model)
  {
    const std::string step = hcs_test::ModelFile("loft", "step");
    std::string error;
    loft.Model = hcs::OCCTModel::Load(step, error);
    gmsh::clear();
    gmsh::open(step);
    gmsh::vectorpair curves, faces, volumes;
    gmsh::model::getEntities(curves, 1);
    for (const auto& c : curves)
    {
      // Intervals by the curve's main direction: 13 along x, 4 along y, 2 along z.
      std::vector<double> lo, hi, a, b;
      gmsh::model::getParametrizationBounds(1, c.second, lo, hi);
      gmsh::model::getValue(1, c.second, lo, a);
      gmsh::model::getValue(1, c.second, hi, b);
      const double d[3] = { std::abs(b[0] - a[0]), std::abs(b[1] - a[1]), std::abs(b[2] - a[2]) };
      const int axis = d[0] >= d[1] && d[0] >= d[2] ? 0 : (d[1] >= d[2] ? 1 : 2);
      gmsh::model::mesh::setTransfiniteCurve(c.second, (axis == 0 ? 13 : axis == 1 ? 4 : 2) + 1);
    }
    gmsh::model::getEntities(faces, 2);
    for (const auto& f : faces)
    {
      gmsh::model::mesh::setTransfiniteSurface(f.second);
      gmsh::model::mesh::setRecombine(2, f.second);
    }
    gmsh::model::getEntities(volumes, 3);
    for (const auto& v : volumes)
    {
      gmsh::model::mesh::setTransfiniteVolume(v.second);
    }
    gmsh::model::mesh::generate(3);
    loft.Mesh = CurrentGmshMesh();
    gmsh::clear();
  }
  if (!loft.Model || loft.Mesh.NumberOfCells() == 0)
  {
    state.SkipWithError("loft block not built");
    return;
  }
  hcs::SmootherOptions options;
  options.Threads = 1;
  hcs::SmootherResult result;
  for (auto _ : state)
  {
    hcs::SmoothingMesh mesh = loft.Mesh;
    result = hcs::HierarchicalSmoother(loft.Model.get(), options).Run(mesh);
  }
  const std::vector<hcs::SweepRecord>& h = result.History;
  auto perVisit = [&h](std::size_t k)
  { return 1e6 * (h[k].Seconds - h[k - 1].Seconds) / std::max<long long>(1, h[k].NodeVisits); };
  long long visits = 0;
  for (const hcs::SweepRecord& record : h)
  {
    visits += record.NodeVisits;
  }
  state.counters["cells"] = static_cast<double>(loft.Mesh.NumberOfCells());
  state.counters["sweeps"] = static_cast<double>(h.size() - 1);
  state.counters["inverted_in"] = static_cast<double>(h.front().InvertedCount);
  state.counters["inverted_out"] = static_cast<double>(h.back().InvertedCount);
  state.counters["us_per_visit_first"] = h.size() > 1 ? perVisit(1) : 0.0;
  state.counters["us_per_visit_last"] = h.size() > 1 ? perVisit(h.size() - 1) : 0.0;
  state.counters["us_per_visit_mean"] =
    1e6 * (h.back().Seconds - h.front().Seconds) / std::max<long long>(1, visits);
}
#endif

} // namespace

BENCHMARK(BM_SmoothRandomizedHexCube)
  ->Arg(10)
  ->Arg(20)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(1);
BENCHMARK(BM_SmoothRandomizedTetCube)->Arg(12)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SweepOfOptimalHexCube)->Arg(20)->Unit(benchmark::kMillisecond);
#if __has_include("hcsOCCTModel.h")
BENCHMARK(BM_SurfaceVisitsPlanarVsBSpline)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_LoftBlock)->Unit(benchmark::kMillisecond)->Iterations(3);
#endif

BENCHMARK_MAIN();
