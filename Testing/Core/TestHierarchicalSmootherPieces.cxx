// A mesh split into pieces with one ghost layer and smoothed side by side, one thread per
// piece, must give the serial run's nodes and history bit for bit: for 2, 3 and 4 pieces, slab
// and random partitions (random ones make most nodes interface nodes), any owner among a node's
// pieces, shuffled local node numbering, threads inside the pieces, an empty piece, a planar 2D
// mesh (its plane frame is global), a graded anisotropic mesh. The reference is the serial Run
// of the whole mesh; the pieces are built here, independently of the VTK layer.
#include "TestHierarchicalSmootherGeometry.h"
#include "hcsHighOrderTestModels.h"
#include "hcsPieceTestUtilities.h"

#include "hcsDegreeElevation.h"

#include "hcsGlobalColouring.h"
#include "hcsHierarchicalSmoother.h"
#include "hcsHilbertCurve.h"
#include "hcsNodeColouring.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>

namespace
{

using hcs_test::TestPiece;

// Cell -> piece: slabs along x of the cell centroids, or uniformly at random.
std::vector<int> PartitionCells(const hcs::SmoothingMesh& mesh, int pieces, bool random)
{
  std::vector<int> cellPiece(static_cast<std::size_t>(mesh.NumberOfCells()));
  std::mt19937 generator(static_cast<unsigned>(pieces) * 7 + 1);
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    const auto i = static_cast<std::size_t>(c);
    if (random)
    {
      cellPiece[i] = static_cast<int>(generator() % static_cast<unsigned>(pieces));
      continue;
    }
    double x = 0.0;
    const long long count = mesh.CellOffsets[i + 1] - mesh.CellOffsets[i];
    for (long long k = mesh.CellOffsets[i]; k < mesh.CellOffsets[i + 1]; ++k)
    {
      x +=
        mesh
          .Points[3 * static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(k)])];
    }
    cellPiece[i] = std::min(pieces - 1, static_cast<int>(x / static_cast<double>(count) * pieces));
  }
  return cellPiece;
}

// The owner of a node among the (sorted) pieces of its cells.
int LowestPiece(const std::vector<int>& list, long long)
{
  return list.front();
}
int SomePiece(const std::vector<int>& list, long long node)
{
  return list[static_cast<std::size_t>(node * 2654435761u % list.size())];
}

// Every node of every piece, owned or copy, equals the serial node bit for bit.
void ExpectSerialNodes(const hcs::SmoothingMesh& serial, const std::vector<TestPiece>& pieces)
{
  long long differing = 0;
  for (const TestPiece& piece : pieces)
  {
    for (std::size_t i = 0; i < piece.SerialNode.size(); ++i)
    {
      const auto n = static_cast<std::size_t>(piece.SerialNode[i]);
      differing +=
        std::memcmp(&piece.Mesh.Points[3 * i], &serial.Points[3 * n], 3 * sizeof(double)) != 0 ||
        std::memcmp(&piece.Mesh.NodeParameters[2 * i],
          &serial.NodeParameters[2 * n],
          2 * sizeof(double)) != 0;
    }
  }
  EXPECT_EQ(differing, 0) << "node copies differ from the serial run";
}

void ExpectSerialHistory(const hcs::SmootherResult& serial, const hcs::SmootherResult& piece)
{
  EXPECT_EQ(piece.Converged, serial.Converged);
  ASSERT_EQ(piece.History.size(), serial.History.size()) << piece.Message;
  for (std::size_t s = 0; s < serial.History.size(); ++s)
  {
    const hcs::SweepRecord& a = serial.History[s];
    const hcs::SweepRecord& b = piece.History[s];
    EXPECT_EQ(a.Objective, b.Objective) << "sweep " << s;
    EXPECT_EQ(a.Delta, b.Delta) << "sweep " << s;
    EXPECT_EQ(a.MaximumDisplacement, b.MaximumDisplacement) << "sweep " << s;
    EXPECT_EQ(a.MinimumQuality, b.MinimumQuality) << "sweep " << s;
    EXPECT_EQ(a.MeanQuality, b.MeanQuality) << "sweep " << s;
    EXPECT_EQ(a.InvertedCount, b.InvertedCount) << "sweep " << s;
    EXPECT_EQ(a.NodeVisits, b.NodeVisits) << "sweep " << s;
    EXPECT_EQ(a.MovedNodes, b.MovedNodes) << "sweep " << s;
  }
}

struct Case
{
  int Pieces = 2;
  bool RandomCells = false;
  int (*Owner)(const std::vector<int>&, long long) = LowestPiece;
  int Threads = 1;
  double ActiveSetFraction = 0.0;
};

void ExpectPiecesMatchSerial(const hcs::GeometryModel& model,
  const hcs::SmoothingMesh& input,
  const Case& c,
  int sweeps = 12)
{
  hcs::SmootherOptions options;
  options.MaximumSweeps = sweeps;
  options.Threads = 1;
  options.ActiveSetFraction = c.ActiveSetFraction;
  hcs::SmoothingMesh serial = input;
  const hcs::SmootherResult serialResult = hcs::HierarchicalSmoother(&model, options).Run(serial);
  ASSERT_FALSE(serialResult.History.empty()) << serialResult.Message;

  options.Threads = c.Threads;
  std::vector<TestPiece> pieces = hcs_test::SplitMesh(
    input, PartitionCells(input, c.Pieces, c.RandomCells), c.Pieces, 3, c.Owner);
  int mismatches = 0;
  const std::vector<hcs::SmootherResult> results =
    hcs_test::RunPieces(&model, options, pieces, mismatches);
  EXPECT_EQ(mismatches, 0) << "a message longer than its receiver planned";
  for (const hcs::SmootherResult& result : results)
  {
    ExpectSerialHistory(serialResult, result);
  }
  ExpectSerialNodes(serial, pieces);
}

} // namespace

TEST(HierarchicalSmootherPieces, TangledTetrahedraMatchTheSerialRunOnAnyPartition)
{
  hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 5;
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, true);
  hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 23);
  for (const int pieces : { 2, 3, 4 })
  {
    for (const bool random : { false, true })
    {
      SCOPED_TRACE(std::to_string(pieces) + (random ? " random pieces" : " slabs"));
      ExpectPiecesMatchSerial(model, input, { pieces, random, random ? SomePiece : LowestPiece });
    }
  }
}

TEST(HierarchicalSmootherPieces, HexahedraWithThreadsInsideThePieces)
{
  hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  model.ThreadSafeClones = true;
  const int n = 6;
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, false);
  hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 5);
  ExpectPiecesMatchSerial(model, input, { 2, true, SomePiece, 2 });
}

TEST(HierarchicalSmootherPieces, ActiveSetSweepsMatchTheSerialRun)
{
  // A node is revisited when a neighbour moved, and on a piece that neighbour may be a copy
  // moved by another piece: the pieces must mark the same nodes as the serial run.
  hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 5;
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, true);
  hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 31);
  for (const bool random : { false, true })
  {
    SCOPED_TRACE(random ? "random pieces" : "slabs");
    ExpectPiecesMatchSerial(model, input, { 3, random, SomePiece, 1, 1.0 }, 30);
  }
}

TEST(HierarchicalSmootherPieces, LagrangeCellsMatchTheSerialRun)
{
  // The stored Jacobians of Lagrange cells (hcsCellJacobianCache.h, hcsCellCertificateCache.h)
  // are updated one moved node at a time; a piece evaluates a cell whose other nodes move on
  // other pieces less often than the serial run does, so the updates must not depend on when
  // the cell is next evaluated.
  const hcs_test::AnalyticModel model = hcs_highorder_test::CubeModel();
  for (const bool tetrahedra : { false, true })
  {
    SCOPED_TRACE(tetrahedra ? "tetrahedra of order 2" : "hexahedra of order 2");
    const int n = 3;
    const hcs::SmoothingMesh linear = hcs_test::MakeCubeMesh(n, tetrahedra);
    hcs::DegreeElevationOptions options;
    options.Order = 2;
    hcs::DegreeElevationResult elevated = hcs::ElevateDegree(linear, model, options);
    ASSERT_TRUE(elevated.Message.empty()) << elevated.Message;
    hcs_test::RandomizeOnEntities(elevated.Mesh, model, 0.5 / n, 0.2, 0.2, 0.3, 17);
    for (const int pieces : { 2, 3 })
    {
      SCOPED_TRACE(std::to_string(pieces) + " random pieces");
      ExpectPiecesMatchSerial(model, elevated.Mesh, { pieces, true, SomePiece }, 6);
    }
  }
}

TEST(HierarchicalSmootherPieces, PlanarQuadrilateralsShareOnePlaneFrame)
{
  hcs_test::AnalyticModel model = hcs_test::MakeUnitSquareModel();
  const int n = 10;
  hcs::SmoothingMesh input = hcs_test::MakeSquareQuadMesh(n);
  hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 9);
  ExpectPiecesMatchSerial(model, input, { 3, true, SomePiece });
}

TEST(HierarchicalSmootherPieces, GradedAnisotropicMeshWithAnEmptyPiece)
{
  // x -> x^3, z -> z^2 keeps every node on its face of the unit cube and grades the cells from
  // flat slivers near x = 0 to long cells near x = 1.
  hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 6;
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, true);
  auto grade = [](int axis, double t) { return axis == 0 ? t * t * t : axis == 2 ? t * t : t; };
  for (long long node = 0; node < input.NumberOfNodes(); ++node)
  {
    const auto i = static_cast<std::size_t>(node);
    double* p = input.Points.data() + 3 * i;
    const double x[3] = { p[0], p[1], p[2] };
    for (int a = 0; a < 3; ++a)
    {
      p[a] = grade(a, x[a]);
    }
    if (input.NodeDimension[i] == 1 || input.NodeDimension[i] == 2)
    {
      // Parameters are the coordinates along the entity's free axes (increasing axes).
      const int tag = input.NodeTag[i];
      int free[2] = { 0, 0 };
      int count = 0;
      if (input.NodeDimension[i] == 1)
      {
        free[count++] = (tag - 1) / 4;
      }
      else
      {
        const int fixed = (tag - 1) / 2;
        for (int a = 0; a < 3; ++a)
        {
          if (a != fixed)
          {
            free[count++] = a;
          }
        }
      }
      for (int k = 0; k < count; ++k)
      {
        input.NodeParameters[2 * i + static_cast<std::size_t>(k)] = p[free[k]];
      }
    }
  }
  hcs_test::RandomizeOnEntities(input, model, 0.5 / n, 0.2, 0.2, 0.3, 31);
  // Four pieces, slabs along x, the cells of piece 3 given to piece 2: piece 3 is empty.
  hcs::SmootherOptions options;
  options.MaximumSweeps = 10;
  options.Threads = 1;
  hcs::SmoothingMesh serial = input;
  const hcs::SmootherResult serialResult = hcs::HierarchicalSmoother(&model, options).Run(serial);
  std::vector<int> cellPiece = PartitionCells(input, 4, false);
  for (int& p : cellPiece)
  {
    p = std::min(p, 2);
  }
  std::vector<TestPiece> pieces = hcs_test::SplitMesh(input, cellPiece, 4, 8, SomePiece);
  ASSERT_EQ(pieces[3].Mesh.NumberOfCells(), 0);
  int mismatches = 0;
  const auto results = hcs_test::RunPieces(&model, options, pieces, mismatches);
  EXPECT_EQ(mismatches, 0);
  for (const hcs::SmootherResult& result : results)
  {
    ExpectSerialHistory(serialResult, result);
  }
  ExpectSerialNodes(serial, pieces);
}

TEST(HierarchicalSmootherPieces, AbortOnOnePieceStopsEveryPieceAtTheSameColour)
{
  hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 5;
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, true);
  hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 2);
  std::vector<TestPiece> pieces =
    hcs_test::SplitMesh(input, PartitionCells(input, 3, true), 3, 4, SomePiece);
  hcs::SmootherOptions options;
  options.Threads = 1;
  int calls = 0;
  int mismatches = 0;
  // Only piece 1 asks to stop, at its 5th progress report.
  const auto results = hcs_test::RunPieces(&model,
    options,
    pieces,
    mismatches,
    [&calls](int piece, double) { return piece != 1 || ++calls < 5; });
  for (const hcs::SmootherResult& result : results)
  {
    EXPECT_TRUE(result.Aborted);
    EXPECT_EQ(result.Message, results[0].Message);
  }
  // The copies hold their owners' values: the stop came between colours.
  for (const TestPiece& a : pieces)
  {
    for (const TestPiece& b : pieces)
    {
      for (std::size_t i = 0; i < a.SerialNode.size(); ++i)
      {
        const auto it = std::find(b.SerialNode.begin(), b.SerialNode.end(), a.SerialNode[i]);
        if (it != b.SerialNode.end())
        {
          const auto j = static_cast<std::size_t>(it - b.SerialNode.begin());
          EXPECT_EQ(std::memcmp(&a.Mesh.Points[3 * i], &b.Mesh.Points[3 * j], 24), 0);
        }
      }
    }
  }
}

TEST(HierarchicalSmootherPieces, AnInvalidPieceFailsEveryPiece)
{
  hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(3, true);
  std::vector<TestPiece> pieces =
    hcs_test::SplitMesh(input, PartitionCells(input, 2, false), 2, 1, LowestPiece);
  pieces[1].Piece.CellOwned.pop_back(); // one flag short
  int mismatches = 0;
  const auto results = hcs_test::RunPieces(&model, hcs::SmootherOptions(), pieces, mismatches);
  EXPECT_TRUE(results[0].History.empty());
  EXPECT_TRUE(results[1].History.empty());
  EXPECT_NE(results[0].Message.find("rank 1"), std::string::npos) << results[0].Message;
  EXPECT_NE(results[1].Message.find("owner flag"), std::string::npos) << results[1].Message;
}

// The smoother's order: Hilbert keys through the whole mesh's node box, ties by global id.
std::vector<hcs::ColouringRank> HilbertRanks(const hcs::SmoothingMesh& mesh,
  const double lower[3],
  const double upper[3],
  const std::vector<long long>& ids)
{
  std::vector<hcs::ColouringRank> ranks(static_cast<std::size_t>(mesh.NumberOfNodes()));
  for (std::size_t n = 0; n < ranks.size(); ++n)
  {
    ranks[n].Key = hcs::HilbertKey(mesh.Points.data() + 3 * n, lower, upper);
    ranks[n].Id = ids[n];
  }
  return ranks;
}

TEST(GlobalColouring, PiecesColourLikeTheSerialGreedyColouring)
{
  const hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(7, true);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  std::vector<long long> interior;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    if (mesh.NodeDimension[static_cast<std::size_t>(n)] == 3)
    {
      interior.push_back(n);
    }
  }
  double lower[3];
  double upper[3];
  hcs::PointBounds(mesh.Points.data(), mesh.NumberOfNodes(), lower, upper);
  std::vector<long long> indices(static_cast<std::size_t>(mesh.NumberOfNodes()));
  std::iota(indices.begin(), indices.end(), 0LL);
  const std::vector<hcs::ColouringRank> serialRanks = HilbertRanks(mesh, lower, upper, indices);
  std::vector<int> serialColour(static_cast<std::size_t>(mesh.NumberOfNodes()), -1);
  const hcs::StageColouring serial = hcs::ColourStage(
    mesh, topology, interior, hcs::PieceCollectives(nullptr), serialColour, &serialRanks);
  // The serial colouring is the greedy one in the order of the ranks.
  std::vector<long long> inOrder = interior;
  std::sort(inOrder.begin(),
    inOrder.end(),
    [&](long long a, long long b) {
      return serialRanks[static_cast<std::size_t>(a)] < serialRanks[static_cast<std::size_t>(b)];
    });
  const std::vector<std::vector<long long>> greedy =
    hcs::ColourIndependentNodes(mesh, topology, inOrder);
  ASSERT_EQ(greedy.size(), serial.Colours.size());
  for (std::size_t c = 0; c < greedy.size(); ++c)
  {
    std::vector<long long> sorted = greedy[c];
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, serial.Colours[c]) << "colour " << c;
  }
  // Independent sets over the whole mesh.
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    std::vector<int> seen;
    for (long long k = mesh.CellOffsets[static_cast<std::size_t>(c)];
         k < mesh.CellOffsets[static_cast<std::size_t>(c) + 1];
         ++k)
    {
      const int colour =
        serialColour[static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(k)])];
      if (colour >= 0)
      {
        EXPECT_EQ(std::count(seen.begin(), seen.end(), colour), 0) << "cell " << c;
        seen.push_back(colour);
      }
    }
  }

  std::vector<TestPiece> pieces =
    hcs_test::SplitMesh(mesh, PartitionCells(mesh, 4, true), 4, 6, SomePiece);
  hcs_test::SharedMemory shared(4);
  std::vector<hcs_test::ThreadCommunicator> communicators;
  for (int p = 0; p < 4; ++p)
  {
    communicators.emplace_back(shared, p);
  }
  std::vector<std::vector<int>> colours(4);
  std::vector<hcs::StageColouring> results(4);
  std::vector<std::thread> threads;
  for (std::size_t p = 0; p < 4; ++p)
  {
    pieces[p].Piece.Communicator = &communicators[p];
    threads.emplace_back(
      [&, p]()
      {
        const TestPiece& piece = pieces[p];
        const hcs::SmoothingTopology t = hcs::SmoothingTopology::Build(piece.Mesh);
        std::vector<long long> owned;
        for (long long n = 0; n < piece.Mesh.NumberOfNodes(); ++n)
        {
          if (piece.Mesh.NodeDimension[static_cast<std::size_t>(n)] == 3 && piece.Piece.OwnsNode(n))
          {
            owned.push_back(n);
          }
        }
        colours[p].assign(static_cast<std::size_t>(piece.Mesh.NumberOfNodes()), -1);
        const std::vector<hcs::ColouringRank> ranks =
          HilbertRanks(piece.Mesh, lower, upper, piece.Piece.NodeGlobalIds);
        results[p] = hcs::ColourStage(
          piece.Mesh, t, owned, hcs::PieceCollectives(&piece.Piece), colours[p], &ranks);
      });
  }
  for (std::thread& t : threads)
  {
    t.join();
  }
  for (std::size_t p = 0; p < 4; ++p)
  {
    EXPECT_EQ(results[p].Colours.size(), serial.Colours.size());
    EXPECT_EQ(results[p].GlobalSizes.size(), serial.GlobalSizes.size());
    for (std::size_t c = 0; c < serial.GlobalSizes.size() && c < results[p].GlobalSizes.size(); ++c)
    {
      EXPECT_EQ(results[p].GlobalSizes[c], serial.GlobalSizes[c]);
    }
    long long differing = 0;
    for (std::size_t i = 0; i < pieces[p].SerialNode.size(); ++i)
    {
      differing += colours[p][i] != serialColour[static_cast<std::size_t>(pieces[p].SerialNode[i])];
    }
    EXPECT_EQ(differing, 0) << "piece " << p;
    // Random pieces make almost every node an interface node, the worst case for the rounds
    // (information: the figure the scaling model of Documentation/distributed.md discusses).
    EXPECT_GT(results[p].Rounds, 0);
    if (p == 0)
    {
      std::printf(
        "%zu colours, %d rounds on 4 random pieces\n", serial.Colours.size(), results[p].Rounds);
    }
  }
}
