#include "hcsMeshPiece.h"

#include <initializer_list>
#include <sstream>

namespace hcs
{

namespace
{

std::string CheckLinkNodes(const MeshPiece& piece,
  const std::vector<long long>& nodes,
  long long count,
  bool owned)
{
  long long previous = -1;
  for (const long long n : nodes)
  {
    if (n < 0 || n >= count || piece.OwnsNode(n) != owned)
    {
      std::ostringstream message;
      message << "link node " << n << " is out of range or " << (owned ? "not owned" : "owned");
      return message.str();
    }
    const long long id = piece.NodeGlobalIds[static_cast<std::size_t>(n)];
    if (id <= previous)
    {
      return "link nodes are not in ascending global id order";
    }
    previous = id;
  }
  return {};
}

template<class T>
void CopyToGhostsOf(const MeshPiece* piece, std::vector<T>& perNode)
{
  if (!piece)
  {
    return;
  }
  std::vector<int> neighbours;
  std::vector<std::vector<double>> send;
  std::vector<std::vector<double>> receive;
  for (const MeshPiece::Link& link : piece->Links)
  {
    neighbours.push_back(link.Piece);
    send.emplace_back();
    for (const long long n : link.Send)
    {
      send.back().push_back(static_cast<double>(perNode[static_cast<std::size_t>(n)]));
    }
    receive.emplace_back(link.Receive.size());
  }
  piece->Communicator->Exchange(neighbours, send, receive);
  for (std::size_t k = 0; k < piece->Links.size(); ++k)
  {
    const std::vector<long long>& copies = piece->Links[k].Receive;
    for (std::size_t i = 0; i < copies.size(); ++i)
    {
      perNode[static_cast<std::size_t>(copies[i])] = static_cast<T>(receive[k][i]);
    }
  }
}

} // namespace

std::string MeshPiece::Validate(const SmoothingMesh& mesh) const
{
  const auto nodes = static_cast<std::size_t>(mesh.NumberOfNodes());
  if (Communicator == nullptr)
  {
    return "the mesh piece has no communicator";
  }
  if (NodeGlobalIds.size() != nodes || NodeOwned.size() != nodes ||
      CellOwned.size() != static_cast<std::size_t>(mesh.NumberOfCells()))
  {
    return "the mesh piece needs one global id and owner flag per node and one per cell";
  }
  int previousPiece = -1;
  for (const Link& link : Links)
  {
    if (link.Piece <= previousPiece || link.Piece == Communicator->Piece() ||
        link.Piece >= Communicator->NumberOfPieces())
    {
      return "the links of a mesh piece must name other pieces, in ascending order";
    }
    previousPiece = link.Piece;
    std::string message = CheckLinkNodes(*this, link.Send, mesh.NumberOfNodes(), true);
    if (message.empty())
    {
      message = CheckLinkNodes(*this, link.Receive, mesh.NumberOfNodes(), false);
    }
    if (!message.empty())
    {
      return message;
    }
  }
  return {};
}

MeshPiece MeshPiece::Renumbered(const std::vector<long long>& newNode,
  const std::vector<long long>& oldCell) const
{
  MeshPiece piece;
  piece.Communicator = Communicator;
  piece.NodeGlobalIds.resize(NodeGlobalIds.size());
  piece.NodeOwned.resize(NodeOwned.size());
  for (std::size_t n = 0; n < newNode.size(); ++n)
  {
    const auto to = static_cast<std::size_t>(newNode[n]);
    piece.NodeGlobalIds[to] = NodeGlobalIds[n];
    piece.NodeOwned[to] = NodeOwned[n];
  }
  piece.CellOwned.resize(CellOwned.size());
  for (std::size_t c = 0; c < oldCell.size(); ++c)
  {
    piece.CellOwned[c] = CellOwned[static_cast<std::size_t>(oldCell[c])];
  }
  piece.Links = Links;
  for (Link& link : piece.Links)
  {
    for (std::vector<long long>* nodes : { &link.Send, &link.Receive })
    {
      for (long long& n : *nodes)
      {
        n = newNode[static_cast<std::size_t>(n)];
      }
    }
  }
  return piece;
}

bool PieceCollectives::AllTrue(bool ok, std::string& message) const
{
  if (!Piece_)
  {
    return ok;
  }
  PieceCommunicator& communicator = *Piece_->Communicator;
  // The lowest piece that failed (NumberOfPieces when none did).
  double first = ok ? communicator.NumberOfPieces() : communicator.Piece();
  communicator.Minimum(&first, 1);
  const int failed = static_cast<int>(first);
  if (failed < communicator.NumberOfPieces() && ok)
  {
    message = "the mesh piece of rank " + std::to_string(failed) + " failed (see its message)";
  }
  return failed >= communicator.NumberOfPieces();
}

long long PieceCollectives::Sum(long long value) const
{
  std::int64_t v = value;
  SumIntegers(&v, 1);
  return v;
}

double PieceCollectives::Maximum(double value) const
{
  if (Piece_)
  {
    Piece_->Communicator->Maximum(&value, 1);
  }
  return value;
}

double PieceCollectives::Minimum(double value) const
{
  Minimum(&value, 1);
  return value;
}

void PieceCollectives::SumIntegers(std::int64_t* values, int count) const
{
  if (Piece_)
  {
    Piece_->Communicator->SumIntegers(values, count);
  }
}

void PieceCollectives::Sum(ExactSum& partial) const
{
  if (Piece_)
  {
    std::int64_t integers[ExactSum::IntegerCount];
    partial.ToIntegers(integers);
    Piece_->Communicator->SumIntegers(integers, ExactSum::IntegerCount);
    partial.FromIntegers(integers);
  }
}

void PieceCollectives::CopyToGhosts(std::vector<int>& perNode) const
{
  CopyToGhostsOf(Piece_, perNode);
}

void PieceCollectives::CopyToGhosts(std::vector<double>& perNode) const
{
  CopyToGhostsOf(Piece_, perNode);
}

void PieceCollectives::Minimum(double* values, int count) const
{
  if (Piece_)
  {
    Piece_->Communicator->Minimum(values, count);
  }
}

} // namespace hcs
