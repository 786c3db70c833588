#include "hcsCellJacobianCache.h"

#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

CellJacobianCache::Tables CellJacobianCache::MakeTables(const ReferenceElement& ref)
{
  Tables tables;
  const int d = ref.Dimension();
  const int quadrature = ref.NumberOfQuadraturePoints();
  tables.Points = quadrature + ref.NumberOfSamplePoints();
  for (int a = 0; a < ref.NumberOfNodes(); ++a)
  {
    for (int q = 0; q < tables.Points; ++q)
    {
      const double* b =
        (q < quadrature ? ref.IdealGradients(q) : ref.SampleIdealGradients(q - quadrature)) + d * a;
      tables.Gradients.insert(tables.Gradients.end(), b, b + d);
    }
  }
  for (int q = 0; q < tables.Points; ++q)
  {
    tables.Weights.push_back(q < quadrature ? ref.Weight(q) : ref.SampleWeight(q - quadrature));
  }
  return tables;
}

CellJacobianCache::CellJacobianCache(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  int dimension)
  : Mesh_(&mesh)
  , Topology_(&topology)
  , Dimension_(dimension)
{
  const long long cells = mesh.NumberOfCells();
  Slot_.assign(static_cast<std::size_t>(cells), -1);
  std::size_t jacobians = 0;
  std::size_t coordinates = 0;
  std::vector<const ReferenceElement*> known;
  for (long long c = 0; c < cells; ++c)
  {
    const ReferenceElement& ref = *topology.CellReference[static_cast<std::size_t>(c)];
    if (ref.Order() < 2)
    {
      continue;
    }
    Slot_[static_cast<std::size_t>(c)] = Cells_++;
    const auto found = std::find(known.begin(), known.end(), &ref);
    if (found == known.end())
    {
      known.push_back(&ref);
      Tables_.push_back(MakeTables(ref));
    }
    CellTables_.push_back(
      static_cast<int>(std::find(known.begin(), known.end(), &ref) - known.begin()));
    JacobianOffset_.push_back(jacobians);
    CoordinateOffset_.push_back(coordinates);
    const int points = ref.NumberOfQuadraturePoints() + ref.NumberOfSamplePoints();
    jacobians += static_cast<std::size_t>(points * dimension * dimension);
    coordinates += static_cast<std::size_t>(ref.NumberOfNodes() * dimension);
  }
  Jacobians_.assign(jacobians, 0.0);
  // NaN compares unequal to everything: the first Refresh of a cell computes its S_q.
  Coordinates_.assign(coordinates, std::numeric_limits<double>::quiet_NaN());
  Updates_.assign(static_cast<std::size_t>(Cells_), 0);
}

const CellJacobianCache::Tables& CellJacobianCache::CellTables(long long c) const
{
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  return Tables_[static_cast<std::size_t>(CellTables_[slot])];
}

int CellJacobianCache::Points(long long c) const
{
  return CellTables(c).Points;
}

const double* CellJacobianCache::NodeGradients(long long c, int a) const
{
  const Tables& tables = CellTables(c);
  return tables.Gradients.data() + static_cast<std::size_t>(a * tables.Points * Dimension_);
}

const double* CellJacobianCache::Weights(long long c) const
{
  return CellTables(c).Weights.data();
}

const double* CellJacobianCache::CurrentJacobians(long long c, const double* coordinates) const
{
  Refresh(c, coordinates);
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  return Jacobians_.data() + JacobianOffset_[slot];
}

void CellJacobianCache::Refresh(long long c, const double* coordinates) const
{
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  const Tables& tables = Tables_[static_cast<std::size_t>(CellTables_[slot])];
  const int d = Dimension_;
  const int points = tables.Points;
  const auto nodes = static_cast<int>(Mesh_->CellOffsets[static_cast<std::size_t>(c) + 1] -
                                      Mesh_->CellOffsets[static_cast<std::size_t>(c)]);
  const long long* cellNodes =
    Mesh_->CellConnectivity.data() + Mesh_->CellOffsets[static_cast<std::size_t>(c)];
  double* copy = Coordinates_.data() + CoordinateOffset_[slot];
  double* S = Jacobians_.data() + JacobianOffset_[slot];
  int moved = 0;
  for (int i = 0; i < nodes; ++i)
  {
    const double* x = coordinates + d * cellNodes[i];
    for (int k = 0; k < d; ++k)
    {
      moved += x[k] != copy[d * i + k] ? 1 : 0;
    }
  }
  if (moved == 0)
  {
    return;
  }
  // S_q += (x_new - x_old) b_{q,i}^T for the nodes that moved, or, after as many updates as
  // nodes, S_q = sum_i x_i b_{q,i}^T from scratch (the rounding of updates cannot pile up).
  const bool scratch = Updates_[slot] + moved > nodes;
  if (scratch)
  {
    std::fill(S, S + points * d * d, 0.0);
    std::fill(copy, copy + nodes * d, 0.0);
    Updates_[slot] = 0;
  }
  for (int i = 0; i < nodes; ++i)
  {
    const double* x = coordinates + d * cellNodes[i];
    double u[3] = { 0.0, 0.0, 0.0 };
    bool changed = scratch;
    for (int k = 0; k < d; ++k)
    {
      u[k] = scratch ? x[k] : x[k] - copy[d * i + k];
      changed = changed || x[k] != copy[d * i + k];
      copy[d * i + k] = x[k];
    }
    if (!changed)
    {
      continue;
    }
    const double* B = tables.Gradients.data() + static_cast<std::size_t>(i * points * d);
    for (int q = 0; q < points; ++q)
    {
      const double* b = B + d * q;
      double* Sq = S + q * d * d;
      for (int r = 0; r < d; ++r)
      {
        for (int k = 0; k < d; ++k)
        {
          Sq[r * d + k] += u[r] * b[k];
        }
      }
    }
    Updates_[slot] += scratch ? 0 : 1;
  }
}

template<int N>
double CellJacobianCache::ValueImpl(long long c,
  int a,
  const double* y,
  double delta,
  double exponent) const
{
  using Matrix = Eigen::Matrix<double, N, N, Eigen::RowMajor>;
  using Vector = Eigen::Matrix<double, N, 1>;
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  const Tables& tables = Tables_[static_cast<std::size_t>(CellTables_[slot])];
  const double* S = Jacobians_.data() + JacobianOffset_[slot];
  const double* B = tables.Gradients.data() + static_cast<std::size_t>(a * tables.Points * N);
  const Eigen::Map<const Vector> x(Coordinates_.data() + CoordinateOffset_[slot] + N * a);
  const Vector u = Eigen::Map<const Vector>(y) - x;
  double f = 0.0;
  for (int q = 0; q < tables.Points; ++q)
  {
    const Eigen::Map<const Eigen::Matrix<double, 1, N>> b(B + N * q);
    const Eigen::Matrix<double, N, N> Sq = Eigen::Map<const Matrix>(S + q * N * N) + u * b;
    const double eta = PointwiseDistortion<N>(Sq, delta);
    if (!std::isfinite(eta))
    {
      return std::numeric_limits<double>::infinity();
    }
    const double w = tables.Weights[static_cast<std::size_t>(q)];
    const double e = eta - 1.0;
    double first, second;
    f += exponent == 2.0 ? 0.5 * w * e * e : w * DistortionPenalty(e, exponent, first, second);
  }
  return f;
}

// The closed forms of ElementObjectiveNodeDerivatives (hcsDistortion.h) with S from the
// stored matrices.
template<int N>
double CellJacobianCache::DerivativesImpl(long long c,
  int a,
  const double* y,
  double delta,
  double exponent,
  double* gradient,
  double* hessian) const
{
  using RowMatrix = Eigen::Matrix<double, N, N, Eigen::RowMajor>;
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  const Tables& tables = Tables_[static_cast<std::size_t>(CellTables_[slot])];
  const double* S = Jacobians_.data() + JacobianOffset_[slot];
  const double* B = tables.Gradients.data() + static_cast<std::size_t>(a * tables.Points * N);
  const Eigen::Map<const Vector> x(Coordinates_.data() + CoordinateOffset_[slot] + N * a);
  const Vector u = Eigen::Map<const Vector>(y) - x;
  Eigen::Map<Vector> g(gradient);
  Eigen::Map<RowMatrix> H(hessian);
  g.setZero();
  H.setZero();
  double f = 0.0;
  for (int q = 0; q < tables.Points; ++q)
  {
    const Eigen::Map<const Vector> b(B + N * q);
    const Matrix Sq = Eigen::Map<const RowMatrix>(S + q * N * N) + u * b.transpose();
    const double w = tables.Weights[static_cast<std::size_t>(q)];
    if (!AccumulateNodeDerivatives<N>(Sq, b, w, delta, exponent, f, g, H))
    {
      g.setZero();
      H.setZero();
      return std::numeric_limits<double>::infinity();
    }
  }
  return f;
}

double CellJacobianCache::Value(long long c,
  int a,
  const double* y,
  const double* coordinates,
  double delta,
  double exponent) const
{
  Refresh(c, coordinates);
  return Dimension_ == 2 ? ValueImpl<2>(c, a, y, delta, exponent)
                         : ValueImpl<3>(c, a, y, delta, exponent);
}

double CellJacobianCache::Derivatives(long long c,
  int a,
  const double* y,
  const double* coordinates,
  double delta,
  double* gradient,
  double* hessian,
  double exponent) const
{
  Refresh(c, coordinates);
  return Dimension_ == 2 ? DerivativesImpl<2>(c, a, y, delta, exponent, gradient, hessian)
                         : DerivativesImpl<3>(c, a, y, delta, exponent, gradient, hessian);
}

} // namespace hcs
