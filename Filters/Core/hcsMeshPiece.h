// One piece of a distributed mesh, as the smoother sees it: which nodes and cells it owns, how
// its interface nodes link it with the other pieces, and the collective operations between the
// pieces.
//
// Why an abstract communicator: the core stays free of MPI and of global state. The VTK layer
// implements PieceCommunicator over ParaView's vtkMultiProcessController (one piece per rank);
// the core tests implement it over threads and smooth the pieces of one mesh side by side.
//
// What a piece must hold (the VTK layer builds it, see vtkHCSDistributedMesh.h):
//  - every cell around every owned node (one layer of ghost cells around the owned cells), so
//    that an owned node's visit sees exactly the cells a serial run sees;
//  - its cells in one partition-independent order (ascending global cell id): the cells around
//    a node are then summed in the same order on every piece and in a serial run;
//  - every node exactly once, with a global id shared by all its copies. Exactly one piece owns
//    each node and each cell.
// With that, a distributed run gives the serial run's result bit for bit: the colouring is a
// function of the global ids (hcsGlobalColouring.h), the nodes of one colour share no cell (so
// they can be visited on any piece, in any order), the copies are refreshed after every colour
// (hcsPieceExchange.h) and the global sums are exact (hcsExactSum.h).
#pragma once

#include "hcsExactSum.h"
#include "hcsSmoothingMesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace hcs
{

/// Collective operations between the pieces. Every piece calls them in the same sequence;
/// Exchange involves only the listed neighbours, the others all pieces.
class PieceCommunicator
{
public:
  virtual ~PieceCommunicator() = default;
  virtual int Piece() const = 0;
  virtual int NumberOfPieces() const = 0;
  /// Sends send[k] to piece neighbours[k] and receives receive[k] from it. receive[k] is sized
  /// by the caller to at least what that neighbour sends (room for its longest message: the
  /// message itself says how long it is); a neighbour lists this piece too.
  virtual void Exchange(const std::vector<int>& neighbours,
    const std::vector<std::vector<double>>& send,
    std::vector<std::vector<double>>& receive) = 0;
  /// In place, element-wise over all pieces.
  virtual void SumIntegers(std::int64_t* values, int count) = 0;
  virtual void Minimum(double* values, int count) = 0;
  virtual void Maximum(double* values, int count) = 0;
};

/// Ownership and interface of one piece of a SmoothingMesh (indices are the piece's own).
struct MeshPiece
{
  PieceCommunicator* Communicator = nullptr;
  /// Per node: unique over the whole mesh, equal on every copy, independent of the partition.
  std::vector<long long> NodeGlobalIds;
  /// Per node: 1 when this piece owns (visits) it, 0 for a copy owned by another piece.
  std::vector<unsigned char> NodeOwned;
  /// Per cell: 1 when this piece owns it (the global sums count it here and nowhere else).
  std::vector<unsigned char> CellOwned;

  struct Link
  {
    int Piece = -1;
    /// Owned nodes of which Piece holds a copy, ascending global id.
    std::vector<long long> Send;
    /// Copies of nodes owned by Piece, ascending global id.
    std::vector<long long> Receive;
  };
  std::vector<Link> Links; ///< ascending Piece

  bool OwnsNode(long long n) const { return NodeOwned[static_cast<std::size_t>(n)] != 0; }
  bool OwnsCell(long long c) const { return CellOwned[static_cast<std::size_t>(c)] != 0; }

  /// Empty when the sizes and indices fit `mesh`; otherwise the first problem.
  std::string Validate(const SmoothingMesh& mesh) const;
  /// This piece for its mesh renumbered (hcsMeshReordering.h): newNode[old] is the new index
  /// of node `old`, oldCell[new] the old index of cell `new`. The links keep their order.
  MeshPiece Renumbered(const std::vector<long long>& newNode,
    const std::vector<long long>& oldCell) const;
};

/// The collective steps of a run: with a null piece (a serial run) every one is the identity.
class PieceCollectives
{
public:
  explicit PieceCollectives(const MeshPiece* piece)
    : Piece_(piece)
  {
  }
  const MeshPiece* Piece() const { return Piece_; }
  bool Distributed() const { return Piece_ != nullptr; }

  /// True when every piece passes true. Otherwise `message` becomes, on the pieces that passed
  /// true, a sentence naming the first piece that did not.
  bool AllTrue(bool ok, std::string& message) const;
  long long Sum(long long value) const;
  double Maximum(double value) const;
  double Minimum(double value) const;
  void SumIntegers(std::int64_t* values, int count) const;
  /// Sets every copy's entry of `perNode` (one entry per node) to its owner's.
  void CopyToGhosts(std::vector<int>& perNode) const;
  void CopyToGhosts(std::vector<double>& perNode) const;
  /// Replaces every piece's partial sum by the exact sum of all of them.
  void Sum(ExactSum& partial) const;
  void Minimum(double* values, int count) const;

private:
  const MeshPiece* Piece_;
};

} // namespace hcs
