// The exchange after each colour of a distributed sweep: the owners of the colour's interface
// nodes that moved send their new positions and parameters, and the copies on the other pieces
// take them.
//
// Why after each colour: a visit reads the nodes of the cells around its node. The next colour's
// nodes may have, among those, copies of nodes the last colour just moved on another piece;
// Gauss-Seidel needs the moved values there, exactly as a serial run has them. Only the
// colour's nodes can have moved, and only those that did travel, to the pieces that hold a copy.
// The lists are planned once per run, in ascending global id on both sides; a message is a mask
// (one bit per node of the colour's list, 32 bits in each leading double) followed by the bare
// values of the nodes whose bit is set. A node moved when its values differ, bit for bit, from
// those it last sent (the first message of a list sends every node): that covers whatever a
// visit wrote, and nodes the active set skipped or whose solve did not move cost one bit.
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
    /// [colour][link]: the values last sent of each node of Send (empty before the first).
    std::vector<std::vector<std::vector<double>>> LastSent;
  };

  /// Leading doubles of a message of `nodes` nodes: the mask, 32 bits in each.
  static std::size_t MaskWords(std::size_t nodes) { return (nodes + 31) / 32; }

  /// No piece: every call does nothing.
  explicit PieceExchange(const MeshPiece* piece)
    : Piece_(piece)
  {
  }

  /// Plans stage `stage` (any small index): its colours, from the colour of each node held
  /// (hcsGlobalColouring.h), and the number of parameters its nodes carry.
  void Plan(int stage, int colours, const std::vector<int>& nodeColour, int parameters);

  /// After colour `colour` of stage `stage`: sends the new values of the owned interface nodes
  /// that moved and writes the received ones into mesh.Points / mesh.NodeParameters. Returns
  /// the copies that were updated (so that derived data, like in-plane coordinates, can follow).
  const std::vector<long long>& AfterColour(int stage, int colour, SmoothingMesh& mesh);
  /// The xyz the copies AfterColour updated had before (3 per copy, in its order): the
  /// receiver works out how far the owner moved them (the active set marks on it).
  const std::vector<double>& PreviousPoints() const { return Previous_; }

  /// Doubles sent by this piece so far, masks included (the benchmark's communication volume).
  long long ValuesSent() const { return ValuesSent_; }
  /// Wall time spent in AfterColour so far, waiting for the neighbours included.
  double Seconds() const { return Seconds_; }

private:
  void Pack(StagePlan& plan,
    int colour,
    std::size_t link,
    const SmoothingMesh& mesh,
    std::vector<double>& buffer);
  void Unpack(const StagePlan& plan,
    int colour,
    std::size_t link,
    const std::vector<double>& buffer,
    SmoothingMesh& mesh);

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
