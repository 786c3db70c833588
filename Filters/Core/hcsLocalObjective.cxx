#include "hcsLocalObjective.h"

#include "hcsCellCertificateCache.h"
#include "hcsCellJacobianCache.h"
#include "hcsDeterminantPenalty.h"
#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

namespace hcs
{

namespace
{
// Largest linear element: the hexahedron, 8 nodes of 3 coordinates. (Lagrange cells are
// evaluated through the Jacobian cache, without gathering their coordinates.)
constexpr int MaximumElementCoordinates = 8 * 3;
// Any element, for GlobalValue.
constexpr int MaximumCoordinatesOfAnyElement = 3 * MaximumElementNodeCount;
} // namespace

LocalObjective::LocalObjective(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const double* coordinates,
  const PlanarFrame* plane)
  : Mesh_(&mesh)
  , Topology_(&topology)
  , Coordinates_(coordinates)
  , Plane_(plane)
  , Dimension_(mesh.Dimension)
{
  auto cache = std::make_shared<CellJacobianCache>(mesh, topology, Dimension_);
  if (!cache->Empty())
  {
    Cache_ = cache;
    auto certificates = std::make_shared<CellCertificateCache>(mesh, topology, Dimension_);
    Certificates_ = certificates->Empty() ? nullptr : certificates;
  }
}

void LocalObjective::ToElementCoordinates(const double x[3], double* y) const
{
  if (Dimension_ == 2)
  {
    Plane_->Project(x, y);
  }
  else
  {
    y[0] = x[0];
    y[1] = x[1];
    y[2] = x[2];
  }
}

int LocalObjective::GatherCell(long long cell, int a, const double* y, double* X) const
{
  const auto c = static_cast<std::size_t>(cell);
  const long long begin = Mesh_->CellOffsets[c];
  const int count = static_cast<int>(Mesh_->CellOffsets[c + 1] - begin);
  const long long* nodes = Mesh_->CellConnectivity.data() + begin;
  const int d = Dimension_;
  for (int i = 0; i < count; ++i)
  {
    const double* source = (i == a) ? y : Coordinates_ + d * nodes[i];
    for (int k = 0; k < d; ++k)
    {
      X[d * i + k] = source[k];
    }
  }
  return count;
}

bool LocalObjective::UsesStoredJacobians(long long cell) const
{
  return Cache_ && Cache_->Covers(cell) &&
         (CellRules_ == nullptr || CellRules_[static_cast<std::size_t>(cell)] ==
                                     Topology_->CellReference[static_cast<std::size_t>(cell)]);
}

double LocalObjective::Value(long long node, const double x[3]) const
{
  double y[3];
  ToElementCoordinates(x, y);
  double X[MaximumElementCoordinates];
  double value = 0.0;
  const auto n = static_cast<std::size_t>(node);
  for (long long k = Topology_->NodeCellOffsets[n]; k < Topology_->NodeCellOffsets[n + 1]; ++k)
  {
    const auto slot = static_cast<std::size_t>(k);
    const long long cell = Topology_->NodeCells[slot];
    if (UsesStoredJacobians(cell))
    {
      value += Cache_->Value(
        cell, Topology_->NodeLocalIndex[slot], y, Coordinates_, CellDelta(cell), Exponent_);
      continue;
    }
    GatherCell(cell, Topology_->NodeLocalIndex[slot], y, X);
    value += ElementObjective(CellRule(cell), X, CellDelta(cell), Exponent_);
  }
  return value + NodePenalty(node, y, nullptr, nullptr);
}

double LocalObjective::NodePenalty(long long node, const double* y, double* g, double* H) const
{
  if (PenaltyScales_ == nullptr)
  {
    return 0.0;
  }
  double value = 0.0;
  const auto n = static_cast<std::size_t>(node);
  for (long long k = Topology_->NodeCellOffsets[n]; k < Topology_->NodeCellOffsets[n + 1]; ++k)
  {
    const auto slot = static_cast<std::size_t>(k);
    value += CellPenalty(Topology_->NodeCells[slot], Topology_->NodeLocalIndex[slot], y, g, H);
  }
  return value;
}

double LocalObjective::CellPenalty(long long cell,
  int a,
  const double* y,
  double* gradient,
  double* hessian) const
{
  const double scale = CellPenaltyScale(cell);
  if (!(scale > 0.0))
  {
    return 0.0;
  }
  const auto c = static_cast<std::size_t>(cell);
  const long long* nodes = Mesh_->CellConnectivity.data() + Mesh_->CellOffsets[c];
  std::vector<double> z;
  std::vector<double> dz;
  const int count = DeterminantPenaltyCoefficients(*Topology_->CellReference[c],
    Certificates_.get(),
    cell,
    nodes,
    a,
    y,
    Coordinates_,
    Dimension_,
    scale,
    z,
    gradient != nullptr ? &dz : nullptr);
  const double zero[3] = { 0.0, 0.0, 0.0 };
  return DeterminantPenaltyAt(
    z.data(), dz.empty() ? nullptr : dz.data(), count, Dimension_, zero, gradient, hessian);
}

double LocalObjective::Derivatives(long long node,
  const double x[3],
  double gradient[3],
  double hessian[9]) const
{
  double y[3];
  ToElementCoordinates(x, y);
  double X[MaximumElementCoordinates];
  const int d = Dimension_;
  double g[3] = { 0, 0, 0 };
  double H[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  double value = 0.0;
  const auto n = static_cast<std::size_t>(node);
  for (long long k = Topology_->NodeCellOffsets[n]; k < Topology_->NodeCellOffsets[n + 1]; ++k)
  {
    const auto slot = static_cast<std::size_t>(k);
    const long long cell = Topology_->NodeCells[slot];
    const int a = Topology_->NodeLocalIndex[slot];
    double ge[3];
    double he[9];
    if (UsesStoredJacobians(cell))
    {
      value += Cache_->Derivatives(cell, a, y, Coordinates_, CellDelta(cell), ge, he, Exponent_);
    }
    else
    {
      GatherCell(cell, a, y, X);
      value +=
        ElementObjectiveNodeDerivatives(CellRule(cell), X, a, CellDelta(cell), ge, he, Exponent_);
    }
    for (int i = 0; i < d; ++i)
    {
      g[i] += ge[i];
      for (int j = 0; j < d; ++j)
      {
        H[d * i + j] += he[d * i + j];
      }
    }
  }
  value += NodePenalty(node, y, g, H);
  LiftDerivatives(g, H, gradient, hessian);
  return value;
}

void LocalObjective::LiftDerivatives(const double* g,
  const double* H,
  double gradient[3],
  double hessian[9]) const
{
  if (Dimension_ == 3)
  {
    for (int i = 0; i < 3; ++i)
    {
      gradient[i] = g[i];
    }
    for (int i = 0; i < 9; ++i)
    {
      hessian[i] = H[i];
    }
    return;
  }
  // Lift in-plane derivatives to xyz: grad_x = P g, H_x = P H P^T with P = [e1 e2].
  const Eigen::Vector3d* e[2] = { &Plane_->U, &Plane_->V };
  for (int i = 0; i < 3; ++i)
  {
    gradient[i] = (*e[0])(i)*g[0] + (*e[1])(i)*g[1];
  }
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      double sum = 0.0;
      for (int p = 0; p < 2; ++p)
      {
        for (int q = 0; q < 2; ++q)
        {
          sum += (*e[p])(i)*H[2 * p + q] * (*e[q])(j);
        }
      }
      hessian[3 * i + j] = sum;
    }
  }
}

double LocalObjective::GlobalValue() const
{
  double X[MaximumCoordinatesOfAnyElement];
  double value = 0.0;
  for (long long c = 0; c < Mesh_->NumberOfCells(); ++c)
  {
    GatherCell(c, -1, nullptr, X);
    value += ElementObjective(CellRule(c), X, CellDelta(c), Exponent_) +
             CellPenalty(c, -1, nullptr, nullptr, nullptr);
  }
  return value;
}

} // namespace hcs
