#include "hcsNodeColouring.h"

namespace hcs
{

std::vector<std::vector<long long>> ColourIndependentNodes(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& nodes)
{
  std::vector<int> colour(static_cast<std::size_t>(mesh.NumberOfNodes()), -1);
  std::vector<long long> usedBy; // usedBy[c] == n: colour c is taken by a neighbour of n
  std::vector<std::vector<long long>> colours;
  for (const long long n : nodes)
  {
    const auto i = static_cast<std::size_t>(n);
    for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
    {
      const auto cell = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
      for (long long a = mesh.CellOffsets[cell]; a < mesh.CellOffsets[cell + 1]; ++a)
      {
        const int c =
          colour[static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(a)])];
        if (c >= 0)
        {
          usedBy[static_cast<std::size_t>(c)] = n;
        }
      }
    }
    std::size_t c = 0;
    while (c < colours.size() && usedBy[c] == n)
    {
      ++c;
    }
    if (c == colours.size())
    {
      colours.emplace_back();
      usedBy.push_back(-1);
    }
    colour[i] = static_cast<int>(c);
    colours[c].push_back(n);
  }
  return colours;
}

} // namespace hcs
