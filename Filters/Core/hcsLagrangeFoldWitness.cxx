#include "hcsLagrangeFoldWitness.h"

#include "hcsCertificateRule.h"
#include "hcsDistortion.h"
#include "hcsJacobianValidity.h"
#include "hcsQuadrature.h"
#include "hcsReferenceElement.h"

#include <Eigen/Dense>

#include <algorithm>
#include <limits>
#include <vector>

namespace hcs
{

namespace
{

// det J at master point xi, sign-corrected like the certificate's samples.
double DeterminantAt(const ReferenceElement& ref,
  const JacobianValidity& validity,
  const double* X,
  const double* xi,
  std::vector<double>& dN)
{
  const int dim = ref.Dimension();
  ref.EvaluateShapeFunctions(xi, nullptr, dN.data());
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int i = 0; i < ref.NumberOfNodes(); ++i)
  {
    for (int r = 0; r < dim; ++r)
    {
      for (int c = 0; c < dim; ++c)
      {
        J(r, c) += X[dim * i + r] * dN[static_cast<std::size_t>(dim * i + c)];
      }
    }
  }
  const double det = dim == 3 ? J.determinant() : J.topLeftCorner<2, 2>().determinant();
  return validity.Orientation() * det;
}

// The master point pulled back into the element: the unit box, and for the simplex factors
// (triangle, tetrahedron, the wedge's triangle) the plane where the coordinates sum to 1.
void ClampToMaster(ElementType type, int dim, double* xi)
{
  for (int c = 0; c < dim; ++c)
  {
    xi[c] = std::min(1.0, std::max(0.0, xi[c]));
  }
  const int simplex = type == ElementType::Triangle || type == ElementType::Wedge ? 2
                      : type == ElementType::Tetrahedron                          ? 3
                                                                                  : 0;
  double sum = 0.0;
  for (int c = 0; c < simplex; ++c)
  {
    sum += xi[c];
  }
  if (simplex > 0 && sum > 1.0)
  {
    for (int c = 0; c < simplex; ++c)
    {
      xi[c] /= sum;
    }
  }
}

} // namespace

double FindLagrangeFoldWitness(const ReferenceElement& ref, const double* X, double xi[3])
{
  if (ref.Order() < 2 || !(ElementMinimumDeterminant(ref, X) > 0.0))
  {
    return std::numeric_limits<double>::infinity(); // linear, or the objective sees the fold
  }
  const int dim = ref.Dimension();
  const JacobianValidity& validity = JacobianValidity::Get(ref.Type(), ref.Order());
  std::vector<double> samples(static_cast<std::size_t>(validity.NumberOfSamples()));
  validity.Samples(X, samples.data());
  const auto smallest = std::min_element(samples.begin(), samples.end()) - samples.begin();
  double best = samples[static_cast<std::size_t>(smallest)];
  const double* lattice = validity.Space().LatticePoint(static_cast<int>(smallest));
  std::copy(lattice, lattice + dim, xi);

  // The lattice of an order-p hexahedron has 3p points per direction: refine around the best
  // one with steps of half, a quarter and an eighth of that spacing.
  std::vector<double> dN(static_cast<std::size_t>(ref.NumberOfNodes() * dim));
  double step = 0.5 / (3.0 * ref.Order());
  int neighbours = 1;
  for (int c = 0; c < dim; ++c)
  {
    neighbours *= 3;
  }
  for (int level = 0; level < 3; ++level, step *= 0.5)
  {
    const double centre[3] = { xi[0], xi[1], dim == 3 ? xi[2] : 0.0 };
    for (int offset = 0; offset < neighbours; ++offset)
    {
      double point[3] = { centre[0], centre[1], centre[2] };
      int code = offset;
      for (int c = 0; c < dim; ++c, code /= 3)
      {
        point[c] += step * (code % 3 - 1);
      }
      ClampToMaster(ref.Type(), dim, point);
      const double value = DeterminantAt(ref, validity, X, point, dN);
      if (value < best)
      {
        best = value;
        std::copy(point, point + dim, xi);
      }
    }
  }
  return best;
}

std::unique_ptr<ReferenceElement> LagrangeWitnessReference(ElementType type,
  int order,
  const double xi[3])
{
  QuadratureRule rule = LagrangeQuadrature(type, order);
  double measure = 0.0;
  for (double& w : rule.Weights)
  {
    measure += w;
    w *= 1.0 - WitnessShare;
  }
  rule.Points.insert(rule.Points.end(), xi, xi + rule.Dimension);
  rule.Weights.push_back(WitnessShare * measure);
  return std::make_unique<ReferenceElement>(type, order, rule);
}

} // namespace hcs
