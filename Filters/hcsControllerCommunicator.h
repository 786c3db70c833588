// hcs::PieceCommunicator over ParaView's process controller: one piece per rank.
//
// Why a private copy of the controller: the smoother's messages must never be matched with
// someone else's. PartitionController duplicates the communicator (MPI_Comm_split), so the
// exchanges live in their own context. Point-to-point messages are non-blocking (both sides
// post their sends and receives, then wait), so the order of the neighbours cannot deadlock.
#pragma once

#include "hcsMeshPiece.h"

#include <vtkSmartPointer.h>

class vtkMultiProcessController;

namespace hcs
{

class ControllerCommunicator : public PieceCommunicator
{
public:
  /// Collective over `controller` (which may be null: one piece).
  explicit ControllerCommunicator(vtkMultiProcessController* controller);
  ~ControllerCommunicator() override;

  int Piece() const override { return Piece_; }
  int NumberOfPieces() const override { return Pieces_; }
  void Exchange(const std::vector<int>& neighbours,
    const std::vector<std::vector<double>>& send,
    std::vector<std::vector<double>>& receive) override;
  void SumIntegers(std::int64_t* values, int count) override;
  void Minimum(double* values, int count) override;
  void Maximum(double* values, int count) override;

  /// Variable-size integer messages (the setup handshakes): sends send[k] to neighbours[k] and
  /// returns what each of them sent.
  std::vector<std::vector<long long>> ExchangeIntegers(const std::vector<int>& neighbours,
    const std::vector<std::vector<long long>>& send);
  /// Every rank's `count` values, rank after rank.
  std::vector<long long> AllGather(const long long* values, int count);

private:
  vtkSmartPointer<vtkMultiProcessController> Controller_; ///< the private duplicate
  int Piece_ = 0;
  int Pieces_ = 1;
};

} // namespace hcs
