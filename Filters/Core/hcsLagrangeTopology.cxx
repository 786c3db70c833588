#include "hcsLagrangeTopology.h"

#include "hcsReferenceElement.h"
#include "hcsSmoothingMesh.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace hcs
{

std::vector<LinearFace> LinearElementFaces(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return { { 3, { 0, 1, 2, 0 } } };
    case ElementType::Quadrilateral:
      return { { 4, { 0, 1, 2, 3 } } };
    case ElementType::Tetrahedron:
      return {
        { 3, { 0, 1, 3, 0 } }, { 3, { 1, 2, 3, 0 } }, { 3, { 2, 0, 3, 0 } }, { 3, { 0, 2, 1, 0 } }
      };
    case ElementType::Hexahedron:
      return { { 4, { 0, 4, 7, 3 } },
        { 4, { 1, 2, 6, 5 } },
        { 4, { 0, 1, 5, 4 } },
        { 4, { 3, 7, 6, 2 } },
        { 4, { 0, 3, 2, 1 } },
        { 4, { 4, 5, 6, 7 } } };
    case ElementType::Wedge:
      return { { 3, { 0, 1, 2, 0 } },
        { 3, { 3, 5, 4, 0 } },
        { 4, { 0, 3, 4, 1 } },
        { 4, { 1, 4, 5, 2 } },
        { 4, { 2, 5, 3, 0 } } };
    case ElementType::Pyramid:
      return { { 4, { 0, 3, 2, 1 } },
        { 3, { 0, 1, 4, 0 } },
        { 3, { 1, 2, 4, 0 } },
        { 3, { 2, 3, 4, 0 } },
        { 3, { 3, 0, 4, 0 } } };
  }
  return {};
}

namespace
{
// Bit mask of the vertices with a nonzero weight.
unsigned Support(const std::array<int, 8>& weights, int vertices)
{
  unsigned mask = 0;
  for (int v = 0; v < vertices; ++v)
  {
    if (weights[static_cast<std::size_t>(v)] != 0)
    {
      mask |= 1u << v;
    }
  }
  return mask;
}
} // namespace

LagrangeTopology::LagrangeTopology(ElementType type, int order)
  : Type_(type)
  , Order_(order)
{
  const ReferenceElement& ref = ReferenceElement::Get(type, order);
  const ReferenceElement& linear = ReferenceElement::Get(type);
  const int dim = ref.Dimension();
  const int vertices = linear.NumberOfNodes();
  const double scale = static_cast<double>(order) * order * order;
  int edgeCount = 0;
  const int(*edges)[2] = ElementEdges(type, edgeCount);
  const std::vector<LinearFace> faces = LinearElementFaces(type);
  std::vector<double> N(static_cast<std::size_t>(vertices));
  for (int n = 0; n < ref.NumberOfNodes(); ++n)
  {
    linear.EvaluateShapeFunctions(ref.MasterNodes() + n * dim, N.data(), nullptr);
    LagrangeNodeHost host;
    for (int v = 0; v < vertices; ++v)
    {
      host.Weights[static_cast<std::size_t>(v)] =
        static_cast<int>(std::lround(N[static_cast<std::size_t>(v)] * scale));
    }
    const unsigned support = Support(host.Weights, vertices);
    host.Dimension = dim;
    for (int v = 0; v < vertices; ++v)
    {
      if (support == 1u << v)
      {
        host.Dimension = 0;
        host.Index = v;
      }
    }
    for (int e = 0; e < edgeCount && host.Dimension > 1; ++e)
    {
      if (support == ((1u << edges[e][0]) | (1u << edges[e][1])))
      {
        host.Dimension = 1;
        host.Index = e;
      }
    }
    for (std::size_t f = 0; f < faces.size() && host.Dimension > 2; ++f)
    {
      unsigned mask = 0;
      for (int k = 0; k < faces[f].Count; ++k)
      {
        mask |= 1u << faces[f].Vertices[static_cast<std::size_t>(k)];
      }
      if (support == mask)
      {
        host.Dimension = 2;
        host.Index = static_cast<int>(f);
      }
    }
    Hosts_.push_back(host);
  }
  for (int e = 0; e < edgeCount; ++e)
  {
    const int a = edges[e][0];
    const int b = edges[e][1];
    std::vector<int> chain;
    for (int n = 0; n < ref.NumberOfNodes(); ++n)
    {
      if (Hosts_[static_cast<std::size_t>(n)].Dimension == 1 &&
          Hosts_[static_cast<std::size_t>(n)].Index == e)
      {
        chain.push_back(n);
      }
    }
    // From a to b: decreasing weight of a.
    std::sort(chain.begin(),
      chain.end(),
      [&](int x, int y)
      {
        return Hosts_[static_cast<std::size_t>(x)].Weights[static_cast<std::size_t>(a)] >
               Hosts_[static_cast<std::size_t>(y)].Weights[static_cast<std::size_t>(a)];
      });
    chain.insert(chain.begin(), a);
    chain.push_back(b);
    Chains_.push_back(chain);
  }
}

const LagrangeTopology& LagrangeTopology::Get(ElementType type, int order)
{
  if (order < 1 || order > MaximumLagrangeOrder || (type == ElementType::Pyramid && order != 1))
  {
    throw std::invalid_argument("LagrangeTopology::Get: unsupported family and order");
  }
  static std::array<std::array<std::unique_ptr<LagrangeTopology>, MaximumLagrangeOrder + 1>,
    NumberOfElementTypes>
    topologies;
  static std::array<std::array<std::once_flag, MaximumLagrangeOrder + 1>, NumberOfElementTypes>
    built;
  const auto t = static_cast<std::size_t>(type);
  const auto p = static_cast<std::size_t>(order);
  std::call_once(
    built[t][p], [&]() { topologies[t][p] = std::make_unique<LagrangeTopology>(type, order); });
  return *topologies[t][p];
}

} // namespace hcs
