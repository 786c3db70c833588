// Helpers shared by the distortion tests: random similarity transforms and random
// valid / inverted elements built from the ideal elements.
#pragma once

#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <Eigen/Dense>

#include <random>
#include <vector>

namespace hcs
{
namespace testing
{

inline const ElementType AllElementTypes[] = { ElementType::Triangle,
  ElementType::Quadrilateral,
  ElementType::Tetrahedron,
  ElementType::Hexahedron,
  ElementType::Wedge,
  ElementType::Pyramid };

/// A uniformly random proper rotation of dimension dim (QR of a Gaussian matrix).
inline Eigen::MatrixXd RandomRotation(int dim, std::mt19937& rng)
{
  std::normal_distribution<double> normal;
  Eigen::MatrixXd A(dim, dim);
  for (int i = 0; i < dim * dim; ++i)
  {
    A(i) = normal(rng);
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  Eigen::MatrixXd Q = qr.householderQ();
  if (Q.determinant() < 0)
  {
    Q.col(0) *= -1.0;
  }
  return Q;
}

/// x -> scale * R * y + t applied to the nodes (node-major, dim per node).
inline std::vector<double> Transform(const std::vector<double>& Y,
  int dim,
  const Eigen::MatrixXd& R,
  double scale,
  const Eigen::VectorXd& t)
{
  std::vector<double> X(Y.size());
  for (std::size_t i = 0; i < Y.size() / dim; ++i)
  {
    const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(&Y[i * dim], dim);
    Eigen::Map<Eigen::VectorXd>(&X[i * dim], dim) = scale * R * y + t;
  }
  return X;
}

inline std::vector<double> IdealNodes(const ReferenceElement& ref)
{
  return std::vector<double>(
    ref.IdealNodes(), ref.IdealNodes() + ref.NumberOfNodes() * ref.Dimension());
}

/// The ideal element with every coordinate perturbed uniformly in [-amplitude, amplitude]
/// (the ideal element has unit measure, so edges are of order 1), then moved by a random
/// similarity transform.
inline std::vector<double> PerturbedElement(const ReferenceElement& ref,
  double amplitude,
  std::mt19937& rng)
{
  std::uniform_real_distribution<double> noise(-amplitude, amplitude);
  std::uniform_real_distribution<double> logScale(-3.0, 3.0);
  std::uniform_real_distribution<double> offset(-100.0, 100.0);
  std::vector<double> Y = IdealNodes(ref);
  for (double& y : Y)
  {
    y += noise(rng);
  }
  const int dim = ref.Dimension();
  // Translations of up to 100 element sizes keep about 14 digits in the edge vectors.
  const double scale = std::pow(10.0, logScale(rng));
  Eigen::VectorXd t(dim);
  for (int k = 0; k < dim; ++k)
  {
    t[k] = scale * offset(rng);
  }
  return Transform(Y, dim, RandomRotation(dim, rng), scale, t);
}

/// A random element with ElementMinimumDeterminant > 0 (valid) or < 0 (inverted).
inline std::vector<double> RandomElement(const ReferenceElement& ref,
  bool inverted,
  std::mt19937& rng,
  double amplitude = -1.0)
{
  if (amplitude < 0.0)
  {
    amplitude = inverted ? 0.7 : 0.25;
  }
  for (;;)
  {
    std::vector<double> X = PerturbedElement(ref, amplitude, rng);
    const double m = ElementMinimumDeterminant(ref, X.data());
    if ((m > 0.0) != inverted)
    {
      return X;
    }
  }
}

} // namespace testing
} // namespace hcs
