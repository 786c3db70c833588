// Pieces of one SmoothingMesh smoothed side by side, one thread per piece: a partition of the
// cells into pieces with one ghost layer (built here independently of the VTK layer), and a
// PieceCommunicator over shared memory.
#pragma once

#include "hcsHierarchicalSmoother.h"
#include "hcsMeshPiece.h"

#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <random>
#include <set>
#include <thread>
#include <vector>

namespace hcs_test
{

/// All pieces' threads meet here: a reusable barrier.
class Barrier
{
public:
  explicit Barrier(int count)
    : Count_(count)
  {
  }
  void Wait()
  {
    std::unique_lock<std::mutex> lock(Mutex_);
    const long long generation = Generation_;
    if (++Arrived_ == Count_)
    {
      Arrived_ = 0;
      ++Generation_;
      Condition_.notify_all();
      return;
    }
    Condition_.wait(lock, [&] { return Generation_ != generation; });
  }

private:
  std::mutex Mutex_;
  std::condition_variable Condition_;
  int Count_;
  int Arrived_ = 0;
  long long Generation_ = 0;
};

/// What the pieces share: mailboxes and reduction slots.
struct SharedMemory
{
  explicit SharedMemory(int pieces)
    : Pieces(pieces)
    , Meeting(pieces)
    , Mail(static_cast<std::size_t>(pieces) * static_cast<std::size_t>(pieces))
    , Slots(static_cast<std::size_t>(pieces))
    , RealSlots(static_cast<std::size_t>(pieces))
  {
  }
  int Pieces;
  Barrier Meeting;
  std::vector<std::vector<double>> Mail; ///< [from * Pieces + to]
  std::vector<std::vector<std::int64_t>> Slots;
  std::vector<std::vector<double>> RealSlots;
  long long Exchanges = 0; ///< calls of Exchange by piece 0
};

/// A PieceCommunicator over shared memory; every call is a meeting of all pieces.
class ThreadCommunicator : public hcs::PieceCommunicator
{
public:
  ThreadCommunicator(SharedMemory& shared, int piece)
    : Shared_(shared)
    , Piece_(piece)
  {
  }
  int Piece() const override { return Piece_; }
  int NumberOfPieces() const override { return Shared_.Pieces; }

  void Exchange(const std::vector<int>& neighbours,
    const std::vector<std::vector<double>>& send,
    std::vector<std::vector<double>>& receive) override
  {
    for (std::size_t k = 0; k < neighbours.size(); ++k)
    {
      Shared_.Mail[Box(Piece_, neighbours[k])] = send[k];
    }
    Shared_.Exchanges += Piece_ == 0 ? 1 : 0;
    Shared_.Meeting.Wait();
    for (std::size_t k = 0; k < neighbours.size(); ++k)
    {
      const std::vector<double>& mail = Shared_.Mail[Box(neighbours[k], Piece_)];
      // The receiver must have room for the message: a longer one is a planning error.
      if (mail.size() > receive[k].size())
      {
        Mismatches++;
      }
      std::copy(mail.begin(),
        mail.begin() + static_cast<std::ptrdiff_t>(std::min(mail.size(), receive[k].size())),
        receive[k].begin());
    }
    Shared_.Meeting.Wait();
  }

  void SumIntegers(std::int64_t* values, int count) override
  {
    Reduce(values, count, Shared_.Slots, [](std::int64_t a, std::int64_t b) { return a + b; });
  }
  void Minimum(double* values, int count) override
  {
    Reduce(values, count, Shared_.RealSlots, [](double a, double b) { return std::min(a, b); });
  }
  void Maximum(double* values, int count) override
  {
    Reduce(values, count, Shared_.RealSlots, [](double a, double b) { return std::max(a, b); });
  }

  int Mismatches = 0;

private:
  std::size_t Box(int from, int to) const
  {
    return static_cast<std::size_t>(from) * static_cast<std::size_t>(Shared_.Pieces) +
           static_cast<std::size_t>(to);
  }

  template<class T, class Op>
  void Reduce(T* values, int count, std::vector<std::vector<T>>& slots, Op op)
  {
    slots[static_cast<std::size_t>(Piece_)].assign(values, values + count);
    Shared_.Meeting.Wait();
    for (int k = 0; k < count; ++k)
    {
      T result = slots[0][static_cast<std::size_t>(k)];
      for (int p = 1; p < Shared_.Pieces; ++p)
      {
        result = op(result, slots[static_cast<std::size_t>(p)][static_cast<std::size_t>(k)]);
      }
      values[k] = result;
    }
    Shared_.Meeting.Wait();
  }

  SharedMemory& Shared_;
  int Piece_;
};

/// One piece: its mesh, ownership and links, and which serial node / cell each local one is.
struct TestPiece
{
  hcs::SmoothingMesh Mesh;
  hcs::MeshPiece Piece;
  std::vector<long long> SerialNode; ///< local node -> node of the whole mesh
};

/// Splits `mesh` into pieces: cell c goes to cellPiece[c]; a node is owned by a piece chosen
/// among the pieces of its cells (the one `nodeChoice` picks, from its sorted list); each piece
/// holds its owned cells and every cell around its owned nodes. Local cells keep their serial
/// order (the piece contract); local nodes are shuffled with `seed` (their order must not
/// matter). Global ids are the serial node indices.
inline std::vector<TestPiece> SplitMesh(const hcs::SmoothingMesh& mesh,
  const std::vector<int>& cellPiece,
  int pieces,
  unsigned seed,
  const std::function<int(const std::vector<int>&, long long)>& nodeChoice)
{
  const auto nodes = static_cast<std::size_t>(mesh.NumberOfNodes());
  const auto cells = static_cast<std::size_t>(mesh.NumberOfCells());
  std::vector<std::set<int>> nodePieces(nodes);
  std::vector<std::vector<long long>> nodeCells(nodes);
  for (std::size_t c = 0; c < cells; ++c)
  {
    for (long long k = mesh.CellOffsets[c]; k < mesh.CellOffsets[c + 1]; ++k)
    {
      const auto n = static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(k)]);
      nodePieces[n].insert(cellPiece[c]);
      nodeCells[n].push_back(static_cast<long long>(c));
    }
  }
  std::vector<int> owner(nodes, 0);
  for (std::size_t n = 0; n < nodes; ++n)
  {
    const std::vector<int> list(nodePieces[n].begin(), nodePieces[n].end());
    owner[n] = list.empty() ? 0 : nodeChoice(list, static_cast<long long>(n));
  }
  std::vector<TestPiece> result(static_cast<std::size_t>(pieces));
  std::mt19937 random(seed);
  for (int p = 0; p < pieces; ++p)
  {
    std::set<long long> held; // serial cells of the piece, ascending
    for (std::size_t c = 0; c < cells; ++c)
    {
      if (cellPiece[c] == p)
      {
        held.insert(static_cast<long long>(c));
      }
    }
    for (std::size_t n = 0; n < nodes; ++n)
    {
      if (owner[n] == p)
      {
        held.insert(nodeCells[n].begin(), nodeCells[n].end());
      }
    }
    std::vector<long long> serialNodes;
    for (std::size_t n = 0; n < nodes; ++n)
    {
      if (owner[n] == p && nodeCells[n].empty())
      {
        serialNodes.push_back(static_cast<long long>(n)); // nodes of no cell stay with piece 0
      }
    }
    for (const long long c : held)
    {
      for (long long k = mesh.CellOffsets[static_cast<std::size_t>(c)];
           k < mesh.CellOffsets[static_cast<std::size_t>(c) + 1];
           ++k)
      {
        serialNodes.push_back(mesh.CellConnectivity[static_cast<std::size_t>(k)]);
      }
    }
    std::sort(serialNodes.begin(), serialNodes.end());
    serialNodes.erase(std::unique(serialNodes.begin(), serialNodes.end()), serialNodes.end());
    std::shuffle(serialNodes.begin(), serialNodes.end(), random);
    std::map<long long, long long> local;
    for (std::size_t i = 0; i < serialNodes.size(); ++i)
    {
      local[serialNodes[i]] = static_cast<long long>(i);
    }

    TestPiece& piece = result[static_cast<std::size_t>(p)];
    hcs::SmoothingMesh& m = piece.Mesh;
    m.Dimension = mesh.Dimension;
    piece.SerialNode = serialNodes;
    for (const long long n : serialNodes)
    {
      const auto i = static_cast<std::size_t>(n);
      m.Points.insert(m.Points.end(), mesh.Points.begin() + 3 * i, mesh.Points.begin() + 3 * i + 3);
      m.NodeDimension.push_back(mesh.NodeDimension[i]);
      m.NodeTag.push_back(mesh.NodeTag[i]);
      m.NodeParameters.insert(m.NodeParameters.end(),
        mesh.NodeParameters.begin() + 2 * i,
        mesh.NodeParameters.begin() + 2 * i + 2);
      if (!mesh.Frozen.empty())
      {
        m.Frozen.push_back(mesh.Frozen[i]);
      }
      piece.Piece.NodeGlobalIds.push_back(n);
      piece.Piece.NodeOwned.push_back(owner[i] == p ? 1 : 0);
    }
    m.CellOffsets.push_back(0);
    for (const long long c : held)
    {
      const auto ci = static_cast<std::size_t>(c);
      for (long long k = mesh.CellOffsets[ci]; k < mesh.CellOffsets[ci + 1]; ++k)
      {
        m.CellConnectivity.push_back(local[mesh.CellConnectivity[static_cast<std::size_t>(k)]]);
      }
      m.CellOffsets.push_back(static_cast<long long>(m.CellConnectivity.size()));
      m.CellTypes.push_back(mesh.CellTypes[ci]);
      piece.Piece.CellOwned.push_back(cellPiece[ci] == p ? 1 : 0);
    }
  }
  // Links: copies on piece q of nodes owned by p, in ascending global id on both sides.
  for (int p = 0; p < pieces; ++p)
  {
    for (int q = 0; q < pieces; ++q)
    {
      if (p == q)
      {
        continue;
      }
      hcs::MeshPiece::Link link;
      link.Piece = q;
      std::map<long long, long long> pLocal;
      const TestPiece& a = result[static_cast<std::size_t>(p)];
      const TestPiece& b = result[static_cast<std::size_t>(q)];
      for (std::size_t i = 0; i < a.SerialNode.size(); ++i)
      {
        pLocal[a.SerialNode[i]] = static_cast<long long>(i);
      }
      std::map<long long, long long> qLocal;
      for (std::size_t i = 0; i < b.SerialNode.size(); ++i)
      {
        qLocal[b.SerialNode[i]] = static_cast<long long>(i);
      }
      for (const auto& [serial, i] : pLocal)
      {
        const bool shared = qLocal.count(serial) > 0;
        if (shared && owner[static_cast<std::size_t>(serial)] == p)
        {
          link.Send.push_back(i);
        }
        if (shared && owner[static_cast<std::size_t>(serial)] == q)
        {
          link.Receive.push_back(i);
        }
      }
      if (!link.Send.empty() || !link.Receive.empty())
      {
        result[static_cast<std::size_t>(p)].Piece.Links.push_back(link);
      }
    }
  }
  return result;
}

/// Runs one smoother per piece, each on its own thread, over a ThreadCommunicator.
inline std::vector<hcs::SmootherResult> RunPieces(const hcs::GeometryModel* model,
  const hcs::SmootherOptions& options,
  std::vector<TestPiece>& pieces,
  int& mismatches,
  const std::function<bool(int, double)>& progress = {})
{
  SharedMemory shared(static_cast<int>(pieces.size()));
  std::vector<ThreadCommunicator> communicators;
  for (std::size_t p = 0; p < pieces.size(); ++p)
  {
    communicators.emplace_back(shared, static_cast<int>(p));
  }
  std::vector<hcs::SmootherResult> results(pieces.size());
  std::vector<std::thread> threads;
  for (std::size_t p = 0; p < pieces.size(); ++p)
  {
    pieces[p].Piece.Communicator = &communicators[p];
    threads.emplace_back(
      [&, p]()
      {
        std::function<bool(double)> callback;
        if (progress)
        {
          callback = [&, p](double f) { return progress(static_cast<int>(p), f); };
        }
        results[p] =
          hcs::HierarchicalSmoother(model, options).Run(pieces[p].Mesh, &pieces[p].Piece, callback);
      });
  }
  for (std::thread& t : threads)
  {
    t.join();
  }
  mismatches = 0;
  for (const ThreadCommunicator& c : communicators)
  {
    mismatches += c.Mismatches;
  }
  return results;
}

} // namespace hcs_test
