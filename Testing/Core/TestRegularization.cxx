// The regularised determinant h(sigma), the automatic delta, and the behaviour of the
// regularised objective through inversion.
#include "hcsDistortion.h"
#include "hcsDistortionTestUtilities.h"
#include "hcsRegularization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace hcs;
using namespace hcs::testing;

TEST(Regularization, SatisfiesItsDefiningIdentities)
{
  // h solves h^2 - sigma h - delta^2 = 0, so h(sigma) - h(-sigma) = sigma and
  // h(sigma) h(-sigma) = delta^2. Both are checked far into the cancellation regime.
  for (double delta : { 1e-8, 1e-3, 0.5, 10.0 })
  {
    for (double sigma = -1e6; sigma <= 1e6; sigma = sigma < 0 ? sigma / 3.7 : sigma * 3.7)
    {
      if (sigma > -1e-12 && sigma < 0)
      {
        sigma = 1e-12;
      }
      const double hp = RegularizedDeterminant(sigma, delta);
      const double hm = RegularizedDeterminant(-sigma, delta);
      EXPECT_GT(hp, 0.0);
      EXPECT_NEAR(hp * hm / (delta * delta), 1.0, 1e-14) << sigma << " " << delta;
      EXPECT_NEAR(hp - hm, sigma, 1e-14 * std::max(std::abs(sigma), hp + hm));
    }
  }
}

TEST(Regularization, DerivativesMatchFiniteDifferences)
{
  for (double delta : { 1e-3, 0.5 })
  {
    for (double sigma : { -3.0, -0.1, -1e-3, 0.0, 1e-3, 0.1, 3.0 })
    {
      double dh, d2h;
      RegularizedDeterminantDerivatives(sigma, delta, &dh, &d2h);
      const double step = 1e-4 * std::max(std::abs(sigma), delta);
      auto f = [&](double s) { return RegularizedDeterminant(s, delta); };
      auto g = [&](double s)
      {
        double d;
        RegularizedDeterminantDerivatives(s, delta, &d, nullptr);
        return d;
      };
      const double numeric = (f(sigma + step) - f(sigma - step)) / (2 * step);
      const double numeric2 = (g(sigma + step) - g(sigma - step)) / (2 * step);
      EXPECT_NEAR(dh, numeric, 1e-7 * std::abs(numeric) + 1e-14);
      EXPECT_NEAR(d2h, numeric2, 1e-6 * std::abs(numeric2) + 1e-12);
      EXPECT_GT(dh, 0.0);
      EXPECT_GT(d2h, 0.0);
    }
  }
}

TEST(Regularization, TendsToPositivePartAsDeltaVanishes)
{
  for (double sigma : { -2.0, -1e-3, 1e-3, 2.0 })
  {
    double previous = std::abs(RegularizedDeterminant(sigma, 1e-1) - std::max(sigma, 0.0));
    for (double delta = 1e-2; delta > 1e-9; delta /= 10)
    {
      const double error = std::abs(RegularizedDeterminant(sigma, delta) - std::max(sigma, 0.0));
      EXPECT_LT(error, previous + 1e-300) << sigma << " " << delta;
      // |h - sigma^+| <= delta^2 / |sigma| for |sigma| >> delta.
      if (std::abs(sigma) > 10 * delta)
      {
        EXPECT_LE(error, 1.0001 * delta * delta / std::abs(sigma));
      }
      previous = error;
    }
  }
  EXPECT_EQ(RegularizedDeterminant(-1.0, 0.0), 0.0);
  EXPECT_EQ(RegularizedDeterminant(2.0, 0.0), 2.0);
}

TEST(Regularization, AutomaticDeltaRule)
{
  AutomaticDeltaOptions options;
  // Valid mesh: the floor, scaled by the reference determinant.
  EXPECT_DOUBLE_EQ(AutomaticDelta(0.5, 2.0, options), 2.0 * options.MinimumDelta);
  // Tangled: delta^2 = eps (eps - m) in relative terms.
  const double eps = options.Epsilon;
  const double m = -0.2;
  EXPECT_NEAR(AutomaticDelta(m * 3.0, 3.0, options), 3.0 * std::sqrt(eps * (eps - m)), 1e-15);
  // Scale-free: scaling both determinants scales delta.
  for (double m2 : { -1.0, -1e-3, 0.0, 5e-4, 0.1 })
  {
    EXPECT_NEAR(
      AutomaticDelta(m2 * 1e6, 1e6, options) / 1e6, AutomaticDelta(m2, 1.0, options), 1e-15);
  }
  // Continuous at m = eps (the floor takes over smoothly from below).
  EXPECT_NEAR(
    AutomaticDelta(eps * (1 - 1e-12), 1.0, options), AutomaticDelta(eps, 1.0, options), 1e-8);
}

TEST(Regularization, ObjectiveIsFiniteAndSmoothThroughInversion)
{
  // Push the apex of a regular tetrahedron (and a node of every other type) through the
  // opposite face: sigma crosses 0. With delta > 0 the objective must stay finite, and its
  // derivative along the path (closed form) must match the finite difference everywhere,
  // including at the crossing.
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    const int node = ref.NumberOfNodes() - 1; // a node opposite some face
    std::vector<double> X = IdealNodes(ref);
    // Direction: from the node towards the centroid of the others, long enough to cross.
    std::vector<double> direction(dim, 0.0);
    for (int i = 0; i < ref.NumberOfNodes() - 1; ++i)
    {
      for (int k = 0; k < dim; ++k)
      {
        direction[k] +=
          X[i * dim + k] / (ref.NumberOfNodes() - 1) - (i == 0 ? X[node * dim + k] : 0.0);
      }
    }
    const double delta = 1e-2;
    bool crossed = false;
    double previousMinimum = 1.0;
    for (double t = 0.0; t <= 2.0; t += 0.01)
    {
      std::vector<double> Xt = X;
      for (int k = 0; k < dim; ++k)
      {
        Xt[node * dim + k] += t * direction[k];
      }
      const double minimum = ElementMinimumDeterminant(ref, Xt.data());
      crossed = crossed || (previousMinimum > 0 && minimum <= 0);
      previousMinimum = minimum;
      const double f = ElementObjective(ref, Xt.data(), delta);
      ASSERT_TRUE(std::isfinite(f)) << ElementTypeName(type) << " t " << t;
      double g[3], H[9];
      ElementObjectiveNodeDerivatives(ref, Xt.data(), node, delta, g, H);
      double slope = 0.0;
      for (int k = 0; k < dim; ++k)
      {
        slope += g[k] * direction[k];
      }
      const double h = 1e-6;
      std::vector<double> Xp = Xt, Xm = Xt;
      for (int k = 0; k < dim; ++k)
      {
        Xp[node * dim + k] += h * direction[k];
        Xm[node * dim + k] -= h * direction[k];
      }
      const double numeric =
        (ElementObjective(ref, Xp.data(), delta) - ElementObjective(ref, Xm.data(), delta)) /
        (2 * h);
      EXPECT_NEAR(slope, numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
        << ElementTypeName(type) << " t " << t;
    }
    EXPECT_TRUE(crossed) << ElementTypeName(type) << ": the path must invert the element";
  }
}

TEST(Regularization, ObjectiveMatchesUnregularisedAsDeltaVanishes)
{
  std::mt19937 rng(21);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    for (int trial = 0; trial < 20; ++trial)
    {
      const std::vector<double> X = RandomElement(ref, false, rng);
      const double m = ElementMinimumDeterminant(ref, X.data());
      const double exact = ElementObjective(ref, X.data(), 0.0);
      // h >= sigma, so eta* <= eta and eta* may dip below 1: the error is not monotone in
      // delta, but it is bounded. With delta = rel * m <= rel * sigma at every point,
      // |eta* - eta| <= eta (2/n) rel^2 and, by Cauchy-Schwarz (sum W |eta - 1| <= sqrt(2 f)),
      // |f* - f| <= 1/2 etaMax rel^2 (2 sqrt(2 f) + etaMax rel^2).
      const double etaMax = 1.0 / EvaluateElementQuality(ref, X.data()).Quality * 3.0;
      for (double relative = 1e-1; relative > 1e-7; relative /= 10)
      {
        const double error = std::abs(ElementObjective(ref, X.data(), relative * m) - exact);
        const double r2 = relative * relative;
        EXPECT_LE(error, 0.5 * etaMax * r2 * (2.0 * std::sqrt(2.0 * exact) + etaMax * r2) + 1e-15)
          << ElementTypeName(type) << " exact " << exact << " rel " << relative;
      }
      // delta = 1e-6 m: h = sigma (1 + O(1e-12)); the objective agrees to ~1e-10 relative.
      EXPECT_NEAR(ElementObjective(ref, X.data(), 1e-6 * m), exact, 1e-9 * (exact + 1e-3))
        << ElementTypeName(type);
    }
  }
}
