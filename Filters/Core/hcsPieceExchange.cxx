#include "hcsPieceExchange.h"

#include <algorithm>
#include <chrono>

namespace hcs
{

void PieceExchange::Plan(int stage, int colours, const std::vector<int>& nodeColour, int parameters)
{
  if (!Piece_)
  {
    return;
  }
  if (static_cast<std::size_t>(stage) >= Stages_.size())
  {
    Stages_.resize(static_cast<std::size_t>(stage) + 1);
  }
  StagePlan& plan = Stages_[static_cast<std::size_t>(stage)];
  plan.Parameters = parameters;
  const std::size_t links = Piece_->Links.size();
  plan.Send.assign(static_cast<std::size_t>(colours), std::vector<std::vector<long long>>(links));
  plan.Receive.assign(
    static_cast<std::size_t>(colours), std::vector<std::vector<long long>>(links));
  // The link lists are in ascending global id on both sides, and so stay their per-colour parts.
  for (std::size_t k = 0; k < links; ++k)
  {
    const MeshPiece::Link& link = Piece_->Links[k];
    for (const long long n : link.Send)
    {
      const int c = nodeColour[static_cast<std::size_t>(n)];
      if (c >= 0 && c < colours)
      {
        plan.Send[static_cast<std::size_t>(c)][k].push_back(n);
      }
    }
    for (const long long n : link.Receive)
    {
      const int c = nodeColour[static_cast<std::size_t>(n)];
      if (c >= 0 && c < colours)
      {
        plan.Receive[static_cast<std::size_t>(c)][k].push_back(n);
      }
    }
  }
}

const std::vector<long long>& PieceExchange::AfterColour(int stage, int colour, SmoothingMesh& mesh)
{
  Updated_.clear();
  Previous_.clear();
  if (!Piece_ || static_cast<std::size_t>(stage) >= Stages_.size())
  {
    return Updated_;
  }
  const StagePlan& plan = Stages_[static_cast<std::size_t>(stage)];
  if (static_cast<std::size_t>(colour) >= plan.Send.size())
  {
    return Updated_;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::size_t width = 3 + static_cast<std::size_t>(plan.Parameters);
  const auto& send = plan.Send[static_cast<std::size_t>(colour)];
  const auto& receive = plan.Receive[static_cast<std::size_t>(colour)];
  // Links with nothing to send nor receive in this colour are skipped; both sides know it (the
  // receiver's list is the sender's, filtered by the same colours).
  Neighbours_.clear();
  Active_.clear();
  for (std::size_t k = 0; k < send.size(); ++k)
  {
    if (!send[k].empty() || !receive[k].empty())
    {
      Neighbours_.push_back(Piece_->Links[k].Piece);
      Active_.push_back(k);
    }
  }
  SendBuffers_.resize(Active_.size());
  ReceiveBuffers_.resize(Active_.size());
  for (std::size_t a = 0; a < Active_.size(); ++a)
  {
    const std::size_t k = Active_[a];
    std::vector<double>& buffer = SendBuffers_[a];
    buffer.clear();
    for (const long long n : send[k])
    {
      const auto i = static_cast<std::size_t>(n);
      buffer.insert(buffer.end(), mesh.Points.begin() + 3 * i, mesh.Points.begin() + 3 * i + 3);
      buffer.insert(buffer.end(),
        mesh.NodeParameters.begin() + 2 * i,
        mesh.NodeParameters.begin() + 2 * i + plan.Parameters);
    }
    ValuesSent_ += static_cast<long long>(buffer.size());
    ReceiveBuffers_[a].resize(width * receive[k].size());
  }
  Piece_->Communicator->Exchange(Neighbours_, SendBuffers_, ReceiveBuffers_);
  for (std::size_t a = 0; a < Active_.size(); ++a)
  {
    const std::size_t k = Active_[a];
    const double* values = ReceiveBuffers_[a].data();
    for (const long long n : receive[k])
    {
      const auto i = static_cast<std::size_t>(n);
      Previous_.insert(
        Previous_.end(), mesh.Points.begin() + 3 * i, mesh.Points.begin() + 3 * i + 3);
      std::copy(values, values + 3, mesh.Points.begin() + 3 * i);
      std::copy(values + 3, values + width, mesh.NodeParameters.begin() + 2 * i);
      values += width;
      Updated_.push_back(n);
    }
  }
  Seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Updated_;
}

} // namespace hcs
