#include "hcsPieceExchange.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>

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
  plan.LastSent.assign(static_cast<std::size_t>(colours), std::vector<std::vector<double>>(links));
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

// The message of one link: the mask of the nodes whose values changed since they were last
// sent, then their values; LastSent takes the new values.
void PieceExchange::Pack(StagePlan& plan,
  int colour,
  std::size_t link,
  const SmoothingMesh& mesh,
  std::vector<double>& buffer)
{
  const std::vector<long long>& nodes = plan.Send[static_cast<std::size_t>(colour)][link];
  std::vector<double>& last = plan.LastSent[static_cast<std::size_t>(colour)][link];
  const std::size_t width = 3 + static_cast<std::size_t>(plan.Parameters);
  const bool first = last.empty();
  last.resize(width * nodes.size());
  std::vector<std::uint32_t> mask(MaskWords(nodes.size()), 0);
  buffer.clear();
  buffer.resize(mask.size());
  double values[5];
  for (std::size_t k = 0; k < nodes.size(); ++k)
  {
    const auto i = static_cast<std::size_t>(nodes[k]);
    std::copy(mesh.Points.begin() + 3 * i, mesh.Points.begin() + 3 * i + 3, values);
    std::copy(mesh.NodeParameters.begin() + 2 * i,
      mesh.NodeParameters.begin() + 2 * i + plan.Parameters,
      values + 3);
    double* sent = last.data() + width * k;
    if (!first && std::memcmp(values, sent, width * sizeof(double)) == 0)
    {
      continue;
    }
    std::copy(values, values + width, sent);
    mask[k / 32] |= std::uint32_t{ 1 } << (k % 32);
    buffer.insert(buffer.end(), values, values + width);
  }
  // 32-bit integers are exact in a double.
  std::copy(mask.begin(), mask.end(), buffer.begin());
}

// Writes the values of the copies whose bit is set; records them in Updated_ / Previous_.
void PieceExchange::Unpack(const StagePlan& plan,
  int colour,
  std::size_t link,
  const std::vector<double>& buffer,
  SmoothingMesh& mesh)
{
  const std::vector<long long>& nodes = plan.Receive[static_cast<std::size_t>(colour)][link];
  const std::size_t width = 3 + static_cast<std::size_t>(plan.Parameters);
  const double* values = buffer.data() + MaskWords(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k)
  {
    const auto word = static_cast<std::uint32_t>(buffer[k / 32]);
    if (!(word & (std::uint32_t{ 1 } << (k % 32))))
    {
      continue;
    }
    const auto i = static_cast<std::size_t>(nodes[k]);
    Previous_.insert(Previous_.end(), mesh.Points.begin() + 3 * i, mesh.Points.begin() + 3 * i + 3);
    std::copy(values, values + 3, mesh.Points.begin() + 3 * i);
    std::copy(values + 3, values + width, mesh.NodeParameters.begin() + 2 * i);
    values += width;
    Updated_.push_back(nodes[k]);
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
  StagePlan& plan = Stages_[static_cast<std::size_t>(stage)];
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
    Pack(plan, colour, k, mesh, SendBuffers_[a]);
    ValuesSent_ += static_cast<long long>(SendBuffers_[a].size());
    // Room for the longest message (every node moved); the mask says how much came.
    ReceiveBuffers_[a].resize(MaskWords(receive[k].size()) + width * receive[k].size());
  }
  Piece_->Communicator->Exchange(Neighbours_, SendBuffers_, ReceiveBuffers_);
  for (std::size_t a = 0; a < Active_.size(); ++a)
  {
    Unpack(plan, colour, Active_[a], ReceiveBuffers_[a], mesh);
  }
  Seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Updated_;
}

} // namespace hcs
