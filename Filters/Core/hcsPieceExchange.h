// The exchange after each colour of a distributed sweep: the owners of the colour's interface
// nodes send their new positions and parameters, and the copies on the other pieces take them.
//
// Why after each colour: a visit reads the nodes of the cells around its node. The next colour's
// nodes may have, among those, copies of nodes the last colour just moved on another piece;
// Gauss-Seidel needs the moved values there, exactly as a serial run has them. Only the
// colour's nodes moved, so only they travel, and only to the pieces that hold a copy. The lists
// are planned once per run, in ascending global id on both sides, so a message is bare values.
#pragma once

#include "hcsMeshPiece.h"
#include "hcsSmoothingMesh.h"

#include <vector>

namespace hcs
{

class PieceExchange
{
public:
  /// Values sent per node: xyz, then the first `parameters` (0, 1 or 2) node parameters.
  struct StagePlan
  {
    int Parameters = 0;
    /// [colour][link]: owned nodes to send, copies to receive.
    std::vector<std::vector<std::vector<long long>>> Send;
    std::vector<std::vector<std::vector<long long>>> Receive;
  };

  /// No piece: every call does nothing.
  explicit PieceExchange(const MeshPiece* piece)
    : Piece_(piece)
  {
  }

  /// Plans stage `stage` (any small index): its colours, from the colour of each node held
  /// (hcsGlobalColouring.h), and the number of parameters its nodes carry.
  void Plan(int stage, int colours, const std::vector<int>& nodeColour, int parameters);

  /// After colour `colour` of stage `stage`: sends the owned interface nodes' new values and
  /// writes the received ones into mesh.Points / mesh.NodeParameters. Returns the copies that
  /// were updated (so that derived data, like in-plane coordinates, can follow).
  const std::vector<long long>& AfterColour(int stage, int colour, SmoothingMesh& mesh);
  /// The xyz the copies AfterColour updated had before (3 per copy, in its order): the
  /// receiver works out how far the owner moved them (the active set marks on it).
  const std::vector<double>& PreviousPoints() const { return Previous_; }

  /// Values sent by this piece so far (for the benchmark's communication volume).
  long long ValuesSent() const { return ValuesSent_; }
  /// Wall time spent in AfterColour so far, waiting for the neighbours included.
  double Seconds() const { return Seconds_; }

private:
  const MeshPiece* Piece_;
  std::vector<StagePlan> Stages_;
  std::vector<long long> Updated_;
  std::vector<double> Previous_;
  std::vector<int> Neighbours_;
  std::vector<std::size_t> Active_; ///< the links of the current colour's message
  std::vector<std::vector<double>> SendBuffers_;
  std::vector<std::vector<double>> ReceiveBuffers_;
  long long ValuesSent_ = 0;
  double Seconds_ = 0.0;
};

} // namespace hcs
