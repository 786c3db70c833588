#include "hcsCellCertificateCache.h"

#include "hcsCellJacobianCache.h"
#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

namespace
{

double Determinant(const double* J, int d)
{
  if (d == 2)
  {
    return J[0] * J[3] - J[1] * J[2];
  }
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
         J[2] * (J[3] * J[7] - J[4] * J[6]);
}

// Lattice Jacobian k of a cell whose local node moved by u: the stored J plus the rank-one change
// u g^T, g that node's shape-function gradient at the point (the node's rows of G).
void MovedJacobian(const double* J, const double* u, const double* G, int k, int d, double* Jk)
{
  for (int r = 0; r < d; ++r)
  {
    for (int m = 0; m < d; ++m)
    {
      Jk[r * d + m] = J[k * d * d + r * d + m] + u[r] * G[d * k + m];
    }
  }
}

// out = scale cof(J) g: the gradient of det J with respect to the rows' common vector u when J
// changes by u g^T.
void CofactorTimes(const double* J, const double* g, int d, double scale, double* out)
{
  if (d == 2)
  {
    out[0] = scale * (J[3] * g[0] - J[2] * g[1]);
    out[1] = scale * (-J[1] * g[0] + J[0] * g[1]);
    return;
  }
  for (int i = 0; i < 3; ++i)
  {
    const double* p = J + 3 * ((i + 1) % 3);
    const double* q = J + 3 * ((i + 2) % 3);
    out[i] = scale * ((p[1] * q[2] - p[2] * q[1]) * g[0] + (p[2] * q[0] - p[0] * q[2]) * g[1] +
                       (p[0] * q[1] - p[1] * q[0]) * g[2]);
  }
}

} // namespace

CellCertificateCache::CellCertificateCache(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  int dimension)
  : Mesh_(&mesh)
  , Dimension_(dimension)
{
  const long long cells = mesh.NumberOfCells();
  Slot_.assign(static_cast<std::size_t>(cells), -1);
  std::size_t jacobians = 0;
  std::size_t coordinates = 0;
  for (long long c = 0; c < cells; ++c)
  {
    const ReferenceElement& ref = *topology.CellReference[static_cast<std::size_t>(c)];
    if (ref.Order() < 2 || ref.Dimension() != dimension)
    {
      continue;
    }
    const JacobianValidity& validity = JacobianValidity::Get(ref.Type(), ref.Order());
    const auto size = static_cast<std::size_t>(validity.NumberOfSamples() * dimension * dimension);
    if (sizeof(double) * (jacobians + size) > MaximumBytes)
    {
      continue;
    }
    auto found = std::find_if(
      Tables_.begin(), Tables_.end(), [&](const Tables& t) { return t.Validity == &validity; });
    if (found == Tables_.end())
    {
      Tables tables;
      tables.Validity = &validity;
      for (int a = 0; a < ref.NumberOfNodes(); ++a)
      {
        for (int k = 0; k < validity.NumberOfSamples(); ++k)
        {
          const double* g = validity.SampleGradients(k) + dimension * a;
          tables.Gradients.insert(tables.Gradients.end(), g, g + dimension);
        }
      }
      Tables_.push_back(std::move(tables));
      found = Tables_.end() - 1;
    }
    Slot_[static_cast<std::size_t>(c)] = Cells_++;
    CellTables_.push_back(static_cast<int>(found - Tables_.begin()));
    JacobianOffset_.push_back(jacobians);
    CoordinateOffset_.push_back(coordinates);
    jacobians += size;
    coordinates += static_cast<std::size_t>(ref.NumberOfNodes() * dimension);
  }
  Jacobians_.assign(jacobians, 0.0);
  // NaN compares unequal to everything: the first Refresh of a cell computes its J_k.
  Coordinates_.assign(coordinates, std::numeric_limits<double>::quiet_NaN());
  Updates_.assign(static_cast<std::size_t>(Cells_), 0);
}

const CellCertificateCache::Tables& CellCertificateCache::CellTables(long long c) const
{
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  return Tables_[static_cast<std::size_t>(CellTables_[slot])];
}

void CellCertificateCache::Refresh(long long c, const double* coordinates) const
{
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  const Tables& tables = CellTables(c);
  const int d = Dimension_;
  const int points = tables.Validity->NumberOfSamples();
  const auto begin = Mesh_->CellOffsets[static_cast<std::size_t>(c)];
  const auto nodes = static_cast<int>(Mesh_->CellOffsets[static_cast<std::size_t>(c) + 1] - begin);
  const long long* cellNodes = Mesh_->CellConnectivity.data() + begin;
  double* copy = Coordinates_.data() + CoordinateOffset_[slot];
  double* J = Jacobians_.data() + JacobianOffset_[slot];
  int moved = 0;
  for (int i = 0; i < nodes; ++i)
  {
    const double* x = coordinates + d * cellNodes[i];
    moved += std::equal(x, x + d, copy + d * i) ? 0 : 1;
  }
  if (moved == 0)
  {
    return;
  }
  // J_k += (x_new - x_old) g_{k,i}^T for the nodes that moved, or, after as many updates as
  // nodes, J_k = sum_i x_i g_{k,i}^T from scratch.
  const bool scratch = Updates_[slot] + moved >= nodes; // also the first call (NaN copy)
  if (scratch)
  {
    std::fill(J, J + points * d * d, 0.0);
    std::fill(copy, copy + nodes * d, 0.0);
    Updates_[slot] = 0;
  }
  for (int i = 0; i < nodes; ++i)
  {
    const double* x = coordinates + d * cellNodes[i];
    if (!scratch && std::equal(x, x + d, copy + d * i))
    {
      continue;
    }
    double u[3] = { 0.0, 0.0, 0.0 };
    for (int r = 0; r < d; ++r)
    {
      u[r] = x[r] - copy[d * i + r];
      copy[d * i + r] = x[r];
    }
    const double* G = tables.Gradients.data() + static_cast<std::size_t>(i * points * d);
    for (int k = 0; k < points; ++k)
    {
      double* Jk = J + k * d * d;
      for (int r = 0; r < d; ++r)
      {
        for (int m = 0; m < d; ++m)
        {
          Jk[r * d + m] += u[r] * G[d * k + m];
        }
      }
    }
    Updates_[slot] += scratch ? 0 : 1;
  }
}

void CellCertificateCache::Samples(long long c,
  int a,
  const double* y,
  const double* coordinates,
  double* samples) const
{
  Refresh(c, coordinates);
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  const Tables& tables = CellTables(c);
  const int d = Dimension_;
  const int points = tables.Validity->NumberOfSamples();
  const double orientation = tables.Validity->Orientation();
  const double* J = Jacobians_.data() + JacobianOffset_[slot];
  double u[3] = { 0.0, 0.0, 0.0 };
  const double* G = tables.Gradients.data();
  if (a >= 0)
  {
    const double* x = Coordinates_.data() + CoordinateOffset_[slot] + d * a;
    for (int r = 0; r < d; ++r)
    {
      u[r] = y[r] - x[r];
    }
    G += static_cast<std::size_t>(a * points * d);
  }
  for (int k = 0; k < points; ++k)
  {
    double Jk[9];
    MovedJacobian(J, u, G, k, d, Jk);
    samples[k] = orientation * Determinant(Jk, d);
  }
}

void CellCertificateCache::SamplesAndNodeGradients(long long c,
  int a,
  const double* y,
  const double* coordinates,
  double* samples,
  double* gradients) const
{
  Refresh(c, coordinates);
  const auto slot = static_cast<std::size_t>(Slot_[static_cast<std::size_t>(c)]);
  const Tables& tables = CellTables(c);
  const int d = Dimension_;
  const int points = tables.Validity->NumberOfSamples();
  const double orientation = tables.Validity->Orientation();
  const double* J = Jacobians_.data() + JacobianOffset_[slot];
  const double* x = Coordinates_.data() + CoordinateOffset_[slot] + d * a;
  double u[3] = { 0.0, 0.0, 0.0 };
  for (int r = 0; r < d; ++r)
  {
    u[r] = y[r] - x[r];
  }
  const double* G = tables.Gradients.data() + static_cast<std::size_t>(a * points * d);
  for (int k = 0; k < points; ++k)
  {
    double Jk[9];
    MovedJacobian(J, u, G, k, d, Jk);
    samples[k] = orientation * Determinant(Jk, d);
    CofactorTimes(Jk, G + d * k, d, orientation, gradients + d * k);
  }
}

JacobianCertificate CellCertificateCache::Certify(long long c,
  int a,
  const double* y,
  const double* coordinates,
  const ValidityOptions& options) const
{
  const JacobianValidity& validity = *CellTables(c).Validity;
  // Per thread and reused: the guard certifies the cells around a node on every trial.
  thread_local std::vector<double> samples;
  samples.resize(static_cast<std::size_t>(validity.NumberOfSamples()));
  Samples(c, a, y, coordinates, samples.data());
  return validity.CertifySamples(samples.data(), options);
}

namespace
{

template<int N>
CellProof ProveCachedCellImpl(const CellJacobianCache& jacobians,
  const CellCertificateCache& certificates,
  const ReferenceElement& ref,
  long long c,
  int a,
  long long node,
  const double* y,
  const double* coordinates,
  const ValidityOptions& options)
{
  using Matrix = Eigen::Matrix<double, N, N, Eigen::RowMajor>;
  using Vector = Eigen::Matrix<double, N, 1>;
  // S at the quadrature points and nodes with node a at y: the stored S (brought to
  // `coordinates`) plus u b_a^T, u = y - the node's working position.
  const double* S = jacobians.CurrentJacobians(c, coordinates);
  const double* B = jacobians.NodeGradients(c, a);
  const Vector u = Eigen::Map<const Vector>(y) - Eigen::Map<const Vector>(coordinates + N * node);
  const int quadrature = ref.NumberOfQuadraturePoints();
  const int points = jacobians.Points(c);
  CellProof proof;
  double sum = 0.0;
  for (int q = 0; q < points; ++q)
  {
    const Eigen::Map<const Eigen::Matrix<double, 1, N>> b(B + N * q);
    const Eigen::Matrix<double, N, N> Sq = Eigen::Map<const Matrix>(S + q * N * N) + u * b;
    if (!(Sq.determinant() > 0.0))
    {
      proof.Verdict = JacobianVerdict::Inverted;
      return proof;
    }
    if (q < quadrature)
    {
      const double eta = PointwiseDistortion<N>(Sq, 0.0);
      sum += ref.Weight(q) * eta * eta;
    }
  }
  proof.Verdict = certificates.Certify(c, a, y, coordinates, options).Verdict;
  proof.Quality = proof.Verdict == JacobianVerdict::Valid ? 1.0 / std::sqrt(sum) : 0.0;
  return proof;
}

} // namespace

CellProof ProveCachedCell(const CellJacobianCache& jacobians,
  const CellCertificateCache& certificates,
  const ReferenceElement& ref,
  long long c,
  int a,
  long long node,
  const double* y,
  const double* coordinates,
  const ValidityOptions& options)
{
  return ref.Dimension() == 2
           ? ProveCachedCellImpl<2>(
               jacobians, certificates, ref, c, a, node, y, coordinates, options)
           : ProveCachedCellImpl<3>(
               jacobians, certificates, ref, c, a, node, y, coordinates, options);
}

} // namespace hcs
