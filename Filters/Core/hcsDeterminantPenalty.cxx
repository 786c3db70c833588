#include "hcsDeterminantPenalty.h"

#include "hcsCellCertificateCache.h"
#include "hcsJacobianValidity.h"
#include "hcsReferenceElement.h"

#include <Eigen/Dense>

#include <cmath>

namespace hcs
{

namespace
{

// The lattice samples of det J (sign-corrected) and their gradients with respect to node a at y,
// from the cell's coordinates: J_k = sum_i x_i g_{k,i}^T.
void SamplesFromCoordinates(const JacobianValidity& validity,
  const long long* nodes,
  int count,
  int a,
  const double* y,
  const double* coordinates,
  int d,
  double* samples,
  double* gradients)
{
  for (int k = 0; k < validity.NumberOfSamples(); ++k)
  {
    const double* G = validity.SampleGradients(k);
    Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
    J.topLeftCorner(d, d).setZero();
    for (int i = 0; i < count; ++i)
    {
      const double* x = i == a ? y : coordinates + d * nodes[i];
      for (int r = 0; r < d; ++r)
      {
        for (int m = 0; m < d; ++m)
        {
          J(r, m) += x[r] * G[d * i + m];
        }
      }
    }
    samples[k] = validity.Orientation() * J.determinant();
    if (gradients != nullptr)
    {
      // d det / dJ = cof(J); J changes by u g_a^T when node a moves by u.
      const Eigen::Matrix3d cofactor = J.determinant() * J.inverse().transpose();
      for (int r = 0; r < d; ++r)
      {
        double sum = 0.0;
        for (int m = 0; m < d; ++m)
        {
          sum += cofactor(r, m) * G[d * a + m];
        }
        gradients[d * k + r] = validity.Orientation() * sum;
      }
    }
  }
}

} // namespace

double DeterminantPenaltyScale(const ReferenceElement& ref, double referenceMeasure)
{
  const int d = ref.Dimension();
  const double* J = ref.IdealJacobian();
  if (ref.Order() < 2 || J == nullptr)
  {
    return 0.0;
  }
  const double det =
    d == 2 ? J[0] * J[3] - J[1] * J[2]
           : Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(J).determinant();
  return std::abs(det) * referenceMeasure;
}

int DeterminantPenaltyCoefficients(const ReferenceElement& ref,
  const CellCertificateCache* cache,
  long long cell,
  const long long* nodes,
  int a,
  const double* y,
  const double* coordinates,
  int dimension,
  double scale,
  std::vector<double>& z,
  std::vector<double>* gradients)
{
  if (ref.Order() < 2 || ref.Dimension() != dimension || !(scale > 0.0))
  {
    return 0;
  }
  const JacobianValidity& validity = JacobianValidity::Get(ref.Type(), ref.Order());
  const int K = validity.NumberOfSamples();
  const int d = dimension;
  const bool withGradients = gradients != nullptr && a >= 0;
  // The samples, their gradients (d per point), one gradient component, its coefficients and
  // the transform's scratch.
  std::vector<double> work(static_cast<std::size_t>(K * (d + 4)));
  double* samples = work.data();
  double* interleaved = samples + K;
  double* component = interleaved + K * d;
  double* coefficients = component + K;
  double* scratch = coefficients + K;
  if (cache != nullptr && cache->Covers(cell) && a >= 0)
  {
    cache->SamplesAndNodeGradients(cell, a, y, coordinates, samples, interleaved);
  }
  else
  {
    SamplesFromCoordinates(validity,
      nodes,
      ref.NumberOfNodes(),
      a,
      y,
      coordinates,
      d,
      samples,
      withGradients ? interleaved : nullptr);
  }
  const BezierSpace& space = validity.Space();
  const double inverse = 1.0 / scale;
  z.resize(static_cast<std::size_t>(K));
  space.CoefficientsFromSamples(samples, z.data(), scratch);
  for (double& v : z)
  {
    v *= inverse;
  }
  if (!withGradients)
  {
    return K;
  }
  // Each gradient component is a polynomial of the same space: the same transform.
  gradients->resize(static_cast<std::size_t>(K * d));
  for (int r = 0; r < d; ++r)
  {
    for (int k = 0; k < K; ++k)
    {
      component[k] = interleaved[d * k + r];
    }
    space.CoefficientsFromSamples(component, coefficients, scratch);
    for (int k = 0; k < K; ++k)
    {
      (*gradients)[static_cast<std::size_t>(d * k + r)] = coefficients[k] * inverse;
    }
  }
  return K;
}

double DeterminantPenaltyAt(const double* z,
  const double* c,
  int count,
  int dimension,
  const double* d,
  double* g,
  double* H)
{
  double value = 0.0;
  const int n = dimension;
  for (int k = 0; k < count; ++k)
  {
    double zk = z[k];
    if (c != nullptr)
    {
      for (int r = 0; r < n; ++r)
      {
        zk += c[n * k + r] * d[r];
      }
    }
    double first, second;
    value += DeterminantPenaltyTerm(zk, first, second);
    if (g == nullptr || c == nullptr || first == 0.0)
    {
      continue;
    }
    const double* ck = c + n * k;
    for (int r = 0; r < n; ++r)
    {
      g[r] += first * ck[r];
      for (int m = 0; m < n; ++m)
      {
        H[n * r + m] += second * ck[r] * ck[m];
      }
    }
  }
  return value;
}

} // namespace hcs
