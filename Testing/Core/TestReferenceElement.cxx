// Reference elements: weights, shape functions, ideal elements and corner frames checked
// against properties that hold independently of how they were computed.
#include "hcsDistortionTestUtilities.h"
#include "hcsQuadrature.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace hcs;
using hcs::testing::AllElementTypes;

namespace
{

double Distance(const double* a, const double* b, int dim)
{
  double d = 0.0;
  for (int k = 0; k < dim; ++k)
  {
    d += (a[k] - b[k]) * (a[k] - b[k]);
  }
  return std::sqrt(d);
}

} // namespace

TEST(ReferenceElement, WeightsSumToOneAndArePositive)
{
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    double sum = 0.0;
    for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
    {
      EXPECT_GT(ref.Weight(q), 0.0);
      sum += ref.Weight(q);
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << ElementTypeName(type);
  }
}

TEST(ReferenceElement, ShapeFunctionsInterpolateNodesAndGradientsMatchFiniteDifferences)
{
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    const int n = ref.NumberOfNodes();
    std::vector<double> N(n), dN(n * dim), Np(n), Nm(n);
    // Kronecker property at the nodes (skip the pyramid apex's r, s which are irrelevant).
    for (int j = 0; j < n; ++j)
    {
      ref.EvaluateShapeFunctions(ref.MasterNodes() + j * dim, N.data(), nullptr);
      for (int i = 0; i < n; ++i)
      {
        EXPECT_NEAR(N[i], i == j ? 1.0 : 0.0, 1e-14) << ElementTypeName(type) << " " << i << j;
      }
    }
    // Partition of unity and gradient by central differences at an interior point.
    const double xi[3] = { 0.21, 0.33, 0.4 };
    ref.EvaluateShapeFunctions(xi, N.data(), dN.data());
    double sum = 0.0;
    for (double v : N)
    {
      sum += v;
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    const double h = 1e-6;
    for (int k = 0; k < dim; ++k)
    {
      double xp[3] = { xi[0], xi[1], xi[2] }, xm[3] = { xi[0], xi[1], xi[2] };
      xp[k] += h;
      xm[k] -= h;
      ref.EvaluateShapeFunctions(xp, Np.data(), nullptr);
      ref.EvaluateShapeFunctions(xm, Nm.data(), nullptr);
      for (int i = 0; i < n; ++i)
      {
        EXPECT_NEAR(dN[i * dim + k], (Np[i] - Nm[i]) / (2 * h), 1e-8);
      }
    }
  }
}

TEST(ReferenceElement, IdealElementsAreRegularWithUnitMeasure)
{
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    const double* Y = ref.IdealNodes();
    // Every edge of a corner frame is an edge of the element; all have the same length except
    // the quad/hex (square faces: all edges equal too). Pyramid apex frames are edges too.
    double length = -1.0;
    for (int k = 0; k < ref.NumberOfCornerFrames(); ++k)
    {
      const CornerFrame& f = ref.GetCornerFrame(k);
      for (int j = 0; j < dim; ++j)
      {
        const double d = Distance(Y + f.Node * dim, Y + f.Neighbors[j] * dim, dim);
        if (length < 0)
        {
          length = d;
        }
        EXPECT_NEAR(d, length, 1e-12) << ElementTypeName(type);
      }
    }
    // Unit measure, computed independently of the quadrature where a closed form exists:
    // triangle sqrt(3)/4 a^2, square a^2, tet a^3 / (6 sqrt 2), cube a^3, prism sqrt(3)/4 a^3,
    // pyramid a^3 / (3 sqrt 2).
    double measure = 0.0;
    switch (type)
    {
      case ElementType::Triangle:
        measure = std::sqrt(3.0) / 4.0 * length * length;
        break;
      case ElementType::Quadrilateral:
        measure = length * length;
        break;
      case ElementType::Tetrahedron:
        measure = std::pow(length, 3) / (6.0 * std::sqrt(2.0));
        break;
      case ElementType::Hexahedron:
        measure = std::pow(length, 3);
        break;
      case ElementType::Wedge:
        measure = std::sqrt(3.0) / 4.0 * std::pow(length, 3);
        break;
      case ElementType::Pyramid:
        measure = std::pow(length, 3) / (3.0 * std::sqrt(2.0));
        break;
    }
    EXPECT_NEAR(measure, 1.0, 1e-12) << ElementTypeName(type);
    EXPECT_NEAR(ElementMeasure(ref, Y), 1.0, 1e-12) << ElementTypeName(type);
  }
}

TEST(ReferenceElement, IdealJacobianIsIdentityEverywhere)
{
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
    {
      // S = sum_i y_i b_i^T at the ideal nodes must be the identity.
      const double* B = ref.IdealGradients(q);
      for (int r = 0; r < dim; ++r)
      {
        for (int c = 0; c < dim; ++c)
        {
          double s = 0.0;
          for (int i = 0; i < ref.NumberOfNodes(); ++i)
          {
            s += ref.IdealNodes()[i * dim + r] * B[i * dim + c];
          }
          EXPECT_NEAR(s, r == c ? 1.0 : 0.0, 1e-13) << ElementTypeName(type);
        }
      }
      // And b_i = D(phi_I)^-T grad_xi N_i from the separately stored pieces.
      const double* G = ref.MasterGradients(q);
      const double* Jinv = ref.IdealInverseJacobian(q);
      for (int i = 0; i < ref.NumberOfNodes(); ++i)
      {
        for (int c = 0; c < dim; ++c)
        {
          double b = 0.0;
          for (int k = 0; k < dim; ++k)
          {
            b += Jinv[k * dim + c] * G[i * dim + k];
          }
          EXPECT_NEAR(b, B[i * dim + c], 1e-13);
        }
      }
    }
    for (int k = 0; k < ref.NumberOfCornerFrames(); ++k)
    {
      EXPECT_GT(ref.GetCornerFrame(k).IdealScaledJacobian, 0.0);
    }
  }
}

TEST(ReferenceElement, CornerFramesCoverEveryNode)
{
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    std::vector<int> seen(ref.NumberOfNodes(), 0);
    for (int k = 0; k < ref.NumberOfCornerFrames(); ++k)
    {
      ++seen[ref.GetCornerFrame(k).Node];
    }
    for (int i = 0; i < ref.NumberOfNodes(); ++i)
    {
      const int expected = (type == ElementType::Pyramid && i == 4) ? 4 : 1;
      EXPECT_EQ(seen[i], expected) << ElementTypeName(type) << " node " << i;
    }
  }
}

TEST(Quadrature, RulesIntegratePolynomialsOfTheirDegree)
{
  // Gauss-Legendre with n points integrates x^k on [0, 1] exactly for k <= 2n - 1.
  for (int n = 1; n <= 5; ++n)
  {
    const QuadratureRule rule = GaussLegendreUnitInterval(n);
    for (int k = 0; k <= 2 * n - 1; ++k)
    {
      double sum = 0.0;
      for (int q = 0; q < n; ++q)
      {
        sum += rule.Weights[q] * std::pow(rule.Points[q], k);
      }
      EXPECT_NEAR(sum, 1.0 / (k + 1), 1e-14) << n << " " << k;
    }
  }
  // The default quad, hex and wedge rules blend the Gauss points with the corners (so that the
  // objective sees corner inversions): exact for every function of degree <= 1 in each variable
  // separately, which includes the ideal measure.
  for (ElementType type : { ElementType::Quadrilateral, ElementType::Hexahedron })
  {
    const QuadratureRule rule = DefaultQuadrature(type);
    const int dim = rule.Dimension;
    for (int mask = 0; mask < (1 << dim); ++mask)
    {
      double sum = 0.0, exact = 1.0;
      for (int q = 0; q < rule.NumberOfPoints(); ++q)
      {
        double f = rule.Weights[q];
        for (int d = 0; d < dim; ++d)
        {
          f *= (mask >> d) & 1 ? rule.Points[dim * q + d] : 1.0;
        }
        sum += f;
      }
      for (int d = 0; d < dim; ++d)
      {
        exact *= (mask >> d) & 1 ? 0.5 : 1.0;
      }
      EXPECT_NEAR(sum, exact, 1e-15) << ElementTypeName(type) << " monomial " << mask;
    }
    // Every corner of the unit square / cube is a point of the rule.
    int corners = 0;
    for (int q = 0; q < rule.NumberOfPoints(); ++q)
    {
      bool corner = true;
      for (int d = 0; d < dim; ++d)
      {
        const double x = rule.Points[dim * q + d];
        corner = corner && (x == 0.0 || x == 1.0);
      }
      corners += corner ? 1 : 0;
    }
    EXPECT_EQ(corners, 1 << dim) << ElementTypeName(type);
  }
  // Wedge: over the unit triangle x [0, 1], int 1 = 1/2, int r = 1/6, int r t = 1/12,
  // int (r + s) t = 1/6, and every corner is a point of the rule.
  const QuadratureRule wedge = DefaultQuadrature(ElementType::Wedge);
  double volume = 0.0, r = 0.0, rt = 0.0, rst = 0.0;
  int corners = 0;
  for (int q = 0; q < wedge.NumberOfPoints(); ++q)
  {
    const double* p = &wedge.Points[3 * q];
    volume += wedge.Weights[q];
    r += wedge.Weights[q] * p[0];
    rt += wedge.Weights[q] * p[0] * p[2];
    rst += wedge.Weights[q] * (p[0] + p[1]) * p[2];
    const bool corner = (p[0] == 0 || p[0] == 1) && (p[1] == 0 || p[1] == 1) && p[0] + p[1] <= 1 &&
                        (p[2] == 0 || p[2] == 1);
    corners += corner ? 1 : 0;
  }
  EXPECT_NEAR(volume, 0.5, 1e-15);
  EXPECT_NEAR(r, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(rt, 1.0 / 12.0, 1e-15);
  EXPECT_NEAR(rst, 1.0 / 6.0, 1e-15);
  EXPECT_EQ(corners, 6);
}
