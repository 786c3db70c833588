#include "hcsHarmonicExtension.h"

#include "hcsLagrangeTopology.h"
#include "hcsReferenceElement.h"

#include <Eigen/Dense>

#include <array>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace hcs
{

HarmonicExtension::HarmonicExtension(ElementType type, int order)
{
  const ReferenceElement& ref = ReferenceElement::Get(type, order);
  const LagrangeTopology& topology = LagrangeTopology::Get(type, order);
  const int dim = ref.Dimension();
  const int nodes = ref.NumberOfNodes();
  for (int n = 0; n < nodes; ++n)
  {
    (topology.Host(n).Dimension < dim ? Boundary_ : Interior_).push_back(n);
  }
  // K_ij = sum_q W_q b_qi . b_qj on the ideal element (b: ideal-coordinate gradients).
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nodes, nodes);
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
  {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
      B(ref.IdealGradients(q), nodes, dim);
    K.noalias() += ref.Weight(q) * (B * B.transpose());
  }
  const auto ni = static_cast<Eigen::Index>(Interior_.size());
  const auto nb = static_cast<Eigen::Index>(Boundary_.size());
  Eigen::MatrixXd KII(ni, ni);
  Eigen::MatrixXd KIB(ni, nb);
  for (Eigen::Index i = 0; i < ni; ++i)
  {
    for (Eigen::Index j = 0; j < ni; ++j)
    {
      KII(i, j) = K(Interior_[static_cast<std::size_t>(i)], Interior_[static_cast<std::size_t>(j)]);
    }
    for (Eigen::Index j = 0; j < nb; ++j)
    {
      KIB(i, j) = K(Interior_[static_cast<std::size_t>(i)], Boundary_[static_cast<std::size_t>(j)]);
    }
  }
  // K_II is symmetric positive definite (the Dirichlet problem with fixed boundary).
  const Eigen::MatrixXd E = ni > 0 ? Eigen::MatrixXd(-KII.llt().solve(KIB)) : Eigen::MatrixXd();
  Operator_.resize(static_cast<std::size_t>(ni * nb));
  for (Eigen::Index i = 0; i < ni; ++i)
  {
    for (Eigen::Index j = 0; j < nb; ++j)
    {
      Operator_[static_cast<std::size_t>(i * nb + j)] = E(i, j);
    }
  }
}

void HarmonicExtension::Extend(double* values, int components) const
{
  const std::size_t nb = Boundary_.size();
  for (std::size_t i = 0; i < Interior_.size(); ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      double sum = 0.0;
      for (std::size_t j = 0; j < nb; ++j)
      {
        sum += Operator_[i * nb + j] * values[Boundary_[j] * components + c];
      }
      values[Interior_[i] * components + c] = sum;
    }
  }
}

const HarmonicExtension& HarmonicExtension::Get(ElementType type, int order)
{
  if (order < 2 || order > MaximumLagrangeOrder || type == ElementType::Pyramid)
  {
    throw std::invalid_argument("HarmonicExtension::Get: unsupported family and order");
  }
  static std::array<std::array<std::unique_ptr<HarmonicExtension>, MaximumLagrangeOrder + 1>,
    NumberOfElementTypes>
    operators;
  static std::array<std::array<std::once_flag, MaximumLagrangeOrder + 1>, NumberOfElementTypes>
    built;
  const auto t = static_cast<std::size_t>(type);
  const auto p = static_cast<std::size_t>(order);
  std::call_once(
    built[t][p], [&]() { operators[t][p] = std::make_unique<HarmonicExtension>(type, order); });
  return *operators[t][p];
}

} // namespace hcs
