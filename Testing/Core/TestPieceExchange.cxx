// The exchange after a colour (hcsPieceExchange.h) sends only the interface nodes whose values
// changed since they were last sent: two pieces on threads, piece 0 owning three nodes of which
// piece 1 holds copies. The first message carries every node; then an unchanged colour costs its
// mask alone, and a node moved (or only its parameter changed, even by a bit) arrives with its
// new values, the others untouched. The counts of doubles sent are worked out by hand from the
// message layout (mask words, then xyz + parameters of each moved node).
#include "hcsPieceTestUtilities.h"

#include "hcsPieceExchange.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <thread>

namespace
{

constexpr int Parameters = 2;
constexpr long long Width = 3 + Parameters;

struct Side
{
  hcs::SmoothingMesh Mesh;
  hcs::MeshPiece Piece;
};

// Both pieces hold nodes 0..2 (global ids 10..12), piece 0 owns them; one colour.
Side MakeSide(int piece, hcs::PieceCommunicator& communicator)
{
  Side side;
  side.Mesh.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  side.Mesh.NodeParameters = { 0.1, 0.2, 0.3, 0.4, 0.5, 0.6 };
  side.Piece.Communicator = &communicator;
  side.Piece.NodeGlobalIds = { 10, 11, 12 };
  side.Piece.NodeOwned.assign(3, piece == 0 ? 1 : 0);
  hcs::MeshPiece::Link link;
  link.Piece = 1 - piece;
  (piece == 0 ? link.Send : link.Receive) = { 0, 1, 2 };
  side.Piece.Links = { link };
  return side;
}

struct Round
{
  long long Sent = 0;             ///< by piece 0 in this round
  std::vector<long long> Updated; ///< on piece 1
  std::vector<double> Previous;   ///< on piece 1
};

} // namespace

TEST(PieceExchange, OnlyTheNodesThatChangedTravel)
{
  hcs_test::SharedMemory shared(2);
  hcs_test::ThreadCommunicator c0(shared, 0);
  hcs_test::ThreadCommunicator c1(shared, 1);
  Side sides[2] = { MakeSide(0, c0), MakeSide(1, c1) };
  // Piece 1's copies start stale on purpose: the first message must carry every node.
  sides[1].Mesh.Points[0] = -7.0;
  hcs::PieceExchange exchanges[2] = { hcs::PieceExchange(&sides[0].Piece),
    hcs::PieceExchange(&sides[1].Piece) };
  const std::vector<int> colour(3, 0);
  for (hcs::PieceExchange& e : exchanges)
  {
    e.Plan(0, 1, colour, Parameters);
  }
  // Each round: piece 0 changes its nodes with `edit`, then both exchange.
  auto round = [&](const std::function<void(hcs::SmoothingMesh&)>& edit)
  {
    edit(sides[0].Mesh);
    Round r;
    const long long before = exchanges[0].ValuesSent();
    std::thread other([&] { exchanges[0].AfterColour(0, 0, sides[0].Mesh); });
    r.Updated = exchanges[1].AfterColour(0, 0, sides[1].Mesh);
    r.Previous = exchanges[1].PreviousPoints();
    other.join();
    r.Sent = exchanges[0].ValuesSent() - before;
    EXPECT_EQ(sides[1].Mesh.Points, sides[0].Mesh.Points);
    EXPECT_EQ(sides[1].Mesh.NodeParameters, sides[0].Mesh.NodeParameters);
    return r;
  };

  const Round first = round([](hcs::SmoothingMesh&) {});
  EXPECT_EQ(first.Sent, 1 + 3 * Width);
  EXPECT_EQ(first.Updated, (std::vector<long long>{ 0, 1, 2 }));
  EXPECT_EQ(first.Previous[0], -7.0);

  const Round unchanged = round([](hcs::SmoothingMesh&) {});
  EXPECT_EQ(unchanged.Sent, 1) << "an unchanged colour sends its mask alone";
  EXPECT_TRUE(unchanged.Updated.empty());

  const Round moved = round([](hcs::SmoothingMesh& m) { m.Points[3 * 1 + 2] = 0.25; });
  EXPECT_EQ(moved.Sent, 1 + Width);
  EXPECT_EQ(moved.Updated, (std::vector<long long>{ 1 }));
  EXPECT_EQ(moved.Previous, (std::vector<double>{ 1, 0, 0 }));

  // A parameter alone, and only its sign bit: still a change.
  const Round parameter = round([](hcs::SmoothingMesh& m) { m.NodeParameters[2 * 2 + 1] = 0.0; });
  const Round sign = round([](hcs::SmoothingMesh& m) { m.NodeParameters[2 * 2 + 1] = -0.0; });
  EXPECT_EQ(parameter.Updated, (std::vector<long long>{ 2 }));
  EXPECT_EQ(sign.Updated, (std::vector<long long>{ 2 }));
  EXPECT_TRUE(std::signbit(sides[1].Mesh.NodeParameters[2 * 2 + 1]));

  EXPECT_EQ(c0.Mismatches + c1.Mismatches, 0) << "a message longer than its receiver planned";
}

TEST(PieceExchange, MasksOfLongListsSpanSeveralWords)
{
  // 70 nodes: 3 mask words; nodes 0, 33 and 69 move (one bit in each word).
  hcs_test::SharedMemory shared(2);
  hcs_test::ThreadCommunicator c0(shared, 0);
  hcs_test::ThreadCommunicator c1(shared, 1);
  Side sides[2];
  for (int p = 0; p < 2; ++p)
  {
    Side& s = sides[p];
    s.Mesh.Points.assign(3 * 70, 0.0);
    s.Mesh.NodeParameters.assign(2 * 70, 0.0);
    s.Piece.Communicator = p == 0 ? static_cast<hcs::PieceCommunicator*>(&c0) : &c1;
    s.Piece.NodeOwned.assign(70, p == 0 ? 1 : 0);
    hcs::MeshPiece::Link link;
    link.Piece = 1 - p;
    for (long long n = 0; n < 70; ++n)
    {
      s.Piece.NodeGlobalIds.push_back(n);
      (p == 0 ? link.Send : link.Receive).push_back(n);
    }
    s.Piece.Links = { link };
  }
  hcs::PieceExchange exchanges[2] = { hcs::PieceExchange(&sides[0].Piece),
    hcs::PieceExchange(&sides[1].Piece) };
  for (hcs::PieceExchange& e : exchanges)
  {
    e.Plan(0, 1, std::vector<int>(70, 0), 0);
  }
  std::vector<long long> updated;
  for (int r = 0; r < 2; ++r)
  {
    if (r == 1)
    {
      for (const long long n : { 0, 33, 69 })
      {
        sides[0].Mesh.Points[3 * static_cast<std::size_t>(n)] = 1.0 + static_cast<double>(n);
      }
    }
    std::thread other([&] { exchanges[0].AfterColour(0, 0, sides[0].Mesh); });
    updated = exchanges[1].AfterColour(0, 0, sides[1].Mesh);
    other.join();
  }
  EXPECT_EQ(updated, (std::vector<long long>{ 0, 33, 69 }));
  EXPECT_EQ(exchanges[0].ValuesSent(), (3 + 70 * 3) + (3 + 3 * 3));
  EXPECT_EQ(sides[1].Mesh.Points, sides[0].Mesh.Points);
  EXPECT_EQ(c0.Mismatches + c1.Mismatches, 0);
}
