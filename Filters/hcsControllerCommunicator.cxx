#include "hcsControllerCommunicator.h"

#include <vtkCommunicator.h>
#include <vtkMPICommunicator.h>
#include <vtkMPIController.h>
#include <vtkMultiProcessController.h>

#include <stdexcept>

namespace hcs
{

namespace
{
// One tag for the value messages, one for the handshake sizes and one for their contents.
constexpr int ValuesTag = 48631;
constexpr int SizeTag = 48632;
constexpr int IntegersTag = 48633;

vtkMPICommunicator* MPI(vtkMultiProcessController* controller)
{
  return controller ? vtkMPICommunicator::SafeDownCast(controller->GetCommunicator()) : nullptr;
}
} // namespace

ControllerCommunicator::ControllerCommunicator(vtkMultiProcessController* controller)
{
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    Controller_.TakeReference(controller->PartitionController(0, controller->GetLocalProcessId()));
  }
  if (Controller_)
  {
    Piece_ = Controller_->GetLocalProcessId();
    Pieces_ = Controller_->GetNumberOfProcesses();
  }
}

ControllerCommunicator::~ControllerCommunicator() = default;

void ControllerCommunicator::Exchange(const std::vector<int>& neighbours,
  const std::vector<std::vector<double>>& send,
  std::vector<std::vector<double>>& receive)
{
  vtkMPICommunicator* mpi = MPI(Controller_);
  if (neighbours.empty())
  {
    return;
  }
  if (!mpi)
  {
    throw std::logic_error("distributed smoothing needs an MPI controller");
  }
  std::vector<vtkMPICommunicator::Request> requests(2 * neighbours.size());
  for (std::size_t k = 0; k < neighbours.size(); ++k)
  {
    mpi->NoBlockReceive(receive[k].data(),
      static_cast<int>(receive[k].size()),
      neighbours[k],
      ValuesTag,
      requests[2 * k]);
    mpi->NoBlockSend(send[k].data(),
      static_cast<int>(send[k].size()),
      neighbours[k],
      ValuesTag,
      requests[2 * k + 1]);
  }
  mpi->WaitAll(static_cast<int>(requests.size()), requests.data());
}

std::vector<std::vector<long long>> ControllerCommunicator::ExchangeIntegers(
  const std::vector<int>& neighbours,
  const std::vector<std::vector<long long>>& send)
{
  std::vector<std::vector<long long>> receive(neighbours.size());
  vtkMPICommunicator* mpi = MPI(Controller_);
  if (neighbours.empty())
  {
    return receive;
  }
  if (!mpi)
  {
    throw std::logic_error("distributed smoothing needs an MPI controller");
  }
  // Sizes first, then the contents.
  std::vector<long long> sizes(neighbours.size());
  std::vector<long long> mySizes(neighbours.size());
  std::vector<vtkMPICommunicator::Request> requests(2 * neighbours.size());
  for (std::size_t k = 0; k < neighbours.size(); ++k)
  {
    mySizes[k] = static_cast<long long>(send[k].size());
    mpi->NoBlockReceive(&sizes[k], 1, neighbours[k], SizeTag, requests[2 * k]);
    mpi->NoBlockSend(&mySizes[k], 1, neighbours[k], SizeTag, requests[2 * k + 1]);
  }
  mpi->WaitAll(static_cast<int>(requests.size()), requests.data());
  for (std::size_t k = 0; k < neighbours.size(); ++k)
  {
    receive[k].resize(static_cast<std::size_t>(sizes[k]));
    mpi->NoBlockReceive(
      receive[k].data(), static_cast<int>(sizes[k]), neighbours[k], IntegersTag, requests[2 * k]);
    mpi->NoBlockSend(send[k].data(),
      static_cast<int>(send[k].size()),
      neighbours[k],
      IntegersTag,
      requests[2 * k + 1]);
  }
  mpi->WaitAll(static_cast<int>(requests.size()), requests.data());
  return receive;
}

std::vector<long long> ControllerCommunicator::AllGather(const long long* values, int count)
{
  std::vector<long long> all(static_cast<std::size_t>(count) * static_cast<std::size_t>(Pieces_));
  if (!Controller_)
  {
    std::copy(values, values + count, all.begin());
    return all;
  }
  Controller_->AllGather(values, all.data(), count);
  return all;
}

void ControllerCommunicator::SumIntegers(std::int64_t* values, int count)
{
  if (Controller_ && count > 0)
  {
    std::vector<long long> in(values, values + count);
    std::vector<long long> out(in.size());
    Controller_->AllReduce(in.data(), out.data(), count, vtkCommunicator::SUM_OP);
    std::copy(out.begin(), out.end(), values);
  }
}

void ControllerCommunicator::Minimum(double* values, int count)
{
  if (Controller_ && count > 0)
  {
    std::vector<double> in(values, values + count);
    Controller_->AllReduce(in.data(), values, count, vtkCommunicator::MIN_OP);
  }
}

void ControllerCommunicator::Maximum(double* values, int count)
{
  if (Controller_ && count > 0)
  {
    std::vector<double> in(values, values + count);
    Controller_->AllReduce(in.data(), values, count, vtkCommunicator::MAX_OP);
  }
}

} // namespace hcs
