// The untangling penalty of Lagrange cells (hcsDeterminantPenalty.h) against independent
// references:
// - the normalised coefficients are the Bernstein form of det J: evaluated at random master
//   points they give det J from the shape functions, and an ideal-shaped cell of the reference
//   measure has every coefficient 1 (closed form), for every family and orders 2 to 4;
// - their gradients with respect to one node, from the coordinates and from the stored lattice
//   Jacobians, against central finite differences of the coefficients;
// - the penalty's gradient and Hessian against finite differences;
// - LocalObjective and NodeStencil carry the penalty of the cells given a scale, with
//   derivatives matching finite differences of their values.
#include "hcsHighOrderTestModels.h"

#include "hcsCellCertificateCache.h"
#include "hcsDegreeElevation.h"
#include "hcsDeterminantPenalty.h"
#include "hcsJacobianValidity.h"
#include "hcsLocalObjective.h"
#include "hcsNodeStencil.h"
#include "hcsReferenceElement.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace
{
using namespace hcs_highorder_test;
using hcs::ElementType;

struct Family
{
  ElementType Type;
  const char* Name;
};
const Family Families[] = { { ElementType::Triangle, "triangle" },
  { ElementType::Quadrilateral, "quadrilateral" },
  { ElementType::Tetrahedron, "tetrahedron" },
  { ElementType::Hexahedron, "hexahedron" },
  { ElementType::Wedge, "wedge" } };

// det J (sign-corrected like the certificate) at master point xi from the shape functions.
double DeterminantAt(const hcs::ReferenceElement& ref, const double* X, const double* xi)
{
  const int d = ref.Dimension();
  std::vector<double> dN(static_cast<std::size_t>(d * ref.NumberOfNodes()));
  ref.EvaluateShapeFunctions(xi, nullptr, dN.data());
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J.topLeftCorner(d, d).setZero();
  for (int i = 0; i < ref.NumberOfNodes(); ++i)
    for (int r = 0; r < d; ++r)
      for (int c = 0; c < d; ++c)
        J(r, c) += X[d * i + r] * dN[static_cast<std::size_t>(d * i + c)];
  return hcs::JacobianValidity::Get(ref.Type(), ref.Order()).Orientation() * J.determinant();
}

// A random master point of the family (inside the simplex factors).
std::vector<double> RandomMasterPoint(ElementType type, int d, std::mt19937& rng)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> xi(static_cast<std::size_t>(d));
  for (double& v : xi)
    v = unit(rng);
  const int simplex = type == ElementType::Triangle || type == ElementType::Wedge ? 2
                      : type == ElementType::Tetrahedron                          ? 3
                                                                                  : 0;
  const double sum = std::accumulate(xi.begin(), xi.begin() + simplex, 0.0);
  for (int c = 0; c < simplex && sum > 1.0; ++c)
    xi[static_cast<std::size_t>(c)] *= unit(rng) / sum;
  return xi;
}

// The ideal element's nodes scaled by r, each moved by up to `noise` times r.
std::vector<double> PerturbedIdeal(const hcs::ReferenceElement& ref,
  double r,
  double noise,
  std::mt19937& rng)
{
  std::uniform_real_distribution<double> move(-noise * r, noise * r);
  const int n = ref.Dimension() * ref.NumberOfNodes();
  std::vector<double> X(ref.IdealNodes(), ref.IdealNodes() + n);
  for (double& v : X)
    v = r * v + move(rng);
  return X;
}

std::vector<long long> Identity(int n)
{
  std::vector<long long> nodes(static_cast<std::size_t>(n));
  std::iota(nodes.begin(), nodes.end(), 0LL);
  return nodes;
}

TEST(DeterminantPenalty, CoefficientsAreTheBernsteinFormOfTheDeterminant)
{
  std::mt19937 rng(3);
  for (const Family& family : Families)
  {
    for (int p = 2; p <= 4; ++p)
    {
      SCOPED_TRACE(std::string(family.Name) + " order " + std::to_string(p));
      const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(family.Type, p);
      const int d = ref.Dimension();
      const double r = 0.7;
      const double measure = d == 2 ? r * r : r * r * r;
      const double scale = hcs::DeterminantPenaltyScale(ref, measure);
      ASSERT_GT(scale, 0.0);
      const std::vector<long long> nodes = Identity(ref.NumberOfNodes());
      // The ideal-shaped cell of the reference measure: det J = scale everywhere, z = 1.
      std::vector<double> z;
      const std::vector<double> ideal = PerturbedIdeal(ref, r, 0.0, rng);
      const int K = hcs::DeterminantPenaltyCoefficients(
        ref, nullptr, 0, nodes.data(), -1, nullptr, ideal.data(), d, scale, z, nullptr);
      ASSERT_EQ(K, hcs::JacobianValidity::Get(family.Type, p).NumberOfSamples());
      // (to the rounding of the samples amplified by the sample-to-coefficient map)
      const double rounding =
        1e-14 * hcs::JacobianValidity::Get(family.Type, p).Space().SampleAmplification();
      for (int k = 0; k < K; ++k)
        ASSERT_NEAR(z[static_cast<std::size_t>(k)], 1.0, 1e-12 + rounding) << "coefficient " << k;
      // A curved cell: the Bernstein form evaluates to det J / scale, and bounds it below.
      const std::vector<double> X = PerturbedIdeal(ref, r, 0.15 / p, rng);
      hcs::DeterminantPenaltyCoefficients(
        ref, nullptr, 0, nodes.data(), -1, nullptr, X.data(), d, scale, z, nullptr);
      const hcs::BezierSpace& space = hcs::JacobianValidity::Get(family.Type, p).Space();
      const double lowest = *std::min_element(z.begin(), z.end());
      for (int t = 0; t < 20; ++t)
      {
        const std::vector<double> xi = RandomMasterPoint(family.Type, d, rng);
        const double direct = DeterminantAt(ref, X.data(), xi.data()) / scale;
        EXPECT_NEAR(space.Evaluate(z.data(), xi.data()), direct, 1e-12 + 10 * rounding);
        EXPECT_LE(lowest, direct + 1e-12 + 10 * rounding);
      }
    }
  }
}

// dz/dy of node a from `coordinates` (and, when given, the stored Jacobians) against central
// differences of z.
void CheckGradients(const hcs::ReferenceElement& ref,
  const hcs::CellCertificateCache* cache,
  long long cell,
  const long long* nodes,
  const std::vector<double>& coordinates,
  int a,
  double scale)
{
  const int d = ref.Dimension();
  const double* xa = coordinates.data() + d * nodes[a];
  std::vector<double> y(xa, xa + d);
  std::vector<double> z, dz, zPlus, zMinus;
  const int K = hcs::DeterminantPenaltyCoefficients(
    ref, cache, cell, nodes, a, y.data(), coordinates.data(), d, scale, z, &dz);
  ASSERT_EQ(static_cast<int>(dz.size()), K * d);
  double largest = 0.0;
  for (double v : dz)
    largest = std::max(largest, std::abs(v));
  ASSERT_GT(largest, 0.0);
  // z is affine in y (a rank-one change of every J_k): a large step has no truncation error;
  // what is left is rounding amplified by the sample-to-coefficient map (up to 1e8 and more at
  // order 4), hence the tolerance.
  const double h = 1e-2 * std::cbrt(scale);
  for (int r = 0; r < d; ++r)
  {
    std::vector<double> yp = y, ym = y;
    yp[static_cast<std::size_t>(r)] += h;
    ym[static_cast<std::size_t>(r)] -= h;
    hcs::DeterminantPenaltyCoefficients(
      ref, cache, cell, nodes, a, yp.data(), coordinates.data(), d, scale, zPlus, nullptr);
    hcs::DeterminantPenaltyCoefficients(
      ref, cache, cell, nodes, a, ym.data(), coordinates.data(), d, scale, zMinus, nullptr);
    for (int k = 0; k < K; ++k)
    {
      const auto kk = static_cast<std::size_t>(k);
      const double fd = (zPlus[kk] - zMinus[kk]) / (2 * h);
      ASSERT_NEAR(dz[static_cast<std::size_t>(d * k + r)], fd, 1e-5 * largest)
        << "coefficient " << k << " direction " << r;
    }
  }
}

TEST(DeterminantPenalty, CoefficientGradientsMatchFiniteDifferences)
{
  std::mt19937 rng(8);
  for (const Family& family : Families)
  {
    for (int p = 2; p <= 4; ++p)
    {
      SCOPED_TRACE(std::string(family.Name) + " order " + std::to_string(p));
      const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(family.Type, p);
      const std::vector<long long> nodes = Identity(ref.NumberOfNodes());
      const std::vector<double> X = PerturbedIdeal(ref, 1.3, 0.2 / p, rng);
      const double scale = hcs::DeterminantPenaltyScale(ref, 1.0);
      for (int a : { 0, ref.NumberOfNodes() / 2, ref.NumberOfNodes() - 1 })
        CheckGradients(ref, nullptr, 0, nodes.data(), X, a, scale);
    }
  }
}

hcs::SmoothingMesh TangledCube(int p, bool tetrahedra, unsigned seed, double amplitude = 0.3)
{
  hcs::DegreeElevationOptions options;
  options.Order = p;
  hcs::DegreeElevationResult result =
    hcs::ElevateDegree(hcs_test::MakeCubeMesh(2, tetrahedra), CubeModel(), options);
  EXPECT_TRUE(result.Message.empty()) << result.Message;
  hcs::SmoothingMesh mesh = result.Mesh;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> move(-amplitude / p, amplitude / p);
  for (double& v : mesh.Points)
    v += move(rng);
  return mesh;
}

TEST(DeterminantPenalty, StoredJacobiansGiveTheSameGradients)
{
  for (const bool tetrahedra : { false, true })
  {
    for (int p = 2; p <= 4; ++p)
    {
      SCOPED_TRACE(
        std::string(tetrahedra ? "tetrahedra" : "hexahedra") + " order " + std::to_string(p));
      const hcs::SmoothingMesh mesh = TangledCube(p, tetrahedra, 20u + static_cast<unsigned>(p));
      const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
      const hcs::CellCertificateCache cache(mesh, topology, 3);
      for (long long c : { 0LL, mesh.NumberOfCells() - 1 })
      {
        const hcs::ReferenceElement& ref = *topology.CellReference[static_cast<std::size_t>(c)];
        const long long* nodes = mesh.CellConnectivity.data() + mesh.CellOffsets[c];
        const double scale = hcs::DeterminantPenaltyScale(
          ref, topology.CellReferenceMeasure[static_cast<std::size_t>(c)]);
        const int a = ref.NumberOfNodes() / 3;
        CheckGradients(ref, &cache, c, nodes, mesh.Points, a, scale);
        // Both paths give the same coefficients and gradients at a trial position.
        double y[3];
        for (int r = 0; r < 3; ++r)
          y[r] = mesh.Points[static_cast<std::size_t>(3 * nodes[a] + r)] + 0.01 * (r + 1);
        std::vector<double> z1, g1, z2, g2;
        hcs::DeterminantPenaltyCoefficients(
          ref, &cache, c, nodes, a, y, mesh.Points.data(), 3, scale, z1, &g1);
        hcs::DeterminantPenaltyCoefficients(
          ref, nullptr, c, nodes, a, y, mesh.Points.data(), 3, scale, z2, &g2);
        for (std::size_t k = 0; k < z1.size(); ++k)
          ASSERT_NEAR(z1[k], z2[k], 1e-6 * (1 + std::abs(z2[k])));
        for (std::size_t k = 0; k < g1.size(); ++k)
          ASSERT_NEAR(g1[k], g2[k], 1e-6 * (1 + std::abs(g2[k])));
      }
    }
  }
}

TEST(DeterminantPenalty, PenaltyDerivativesMatchFiniteDifferences)
{
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> value(-0.3, 0.4);
  const int K = 50;
  std::vector<double> z(K), c(3 * K);
  for (double& v : z)
    v = value(rng);
  for (double& v : c)
    v = value(rng);
  // psi is quadratic below tau and 0 above: no coefficient of this draw is within 1e-4 of tau,
  // where a difference of step h would straddle the kink.
  const double h = 1e-6;
  double d[3] = { 0.01, -0.02, 0.03 };
  double g[3] = { 0, 0, 0 };
  double H[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  const double f = hcs::DeterminantPenaltyAt(z.data(), c.data(), K, 3, d, g, H);
  EXPECT_GT(f, 0.0);
  for (int k = 0; k < K; ++k)
  {
    const double zk = z[k] + c[3 * k] * d[0] + c[3 * k + 1] * d[1] + c[3 * k + 2] * d[2];
    ASSERT_GT(std::abs(zk - hcs::DeterminantPenaltyTarget), 1e-4);
  }
  for (int r = 0; r < 3; ++r)
  {
    double dp[3] = { d[0], d[1], d[2] };
    double dm[3] = { d[0], d[1], d[2] };
    dp[r] += h;
    dm[r] -= h;
    const double fp = hcs::DeterminantPenaltyAt(z.data(), c.data(), K, 3, dp, nullptr, nullptr);
    const double fm = hcs::DeterminantPenaltyAt(z.data(), c.data(), K, 3, dm, nullptr, nullptr);
    EXPECT_NEAR(g[r], (fp - fm) / (2 * h), 1e-5 * (1 + std::abs(g[r])));
    double gp[3] = { 0, 0, 0 }, gm[3] = { 0, 0, 0 }, scratch[9];
    hcs::DeterminantPenaltyAt(z.data(), c.data(), K, 3, dp, gp, scratch);
    hcs::DeterminantPenaltyAt(z.data(), c.data(), K, 3, dm, gm, scratch);
    for (int m = 0; m < 3; ++m)
      EXPECT_NEAR(H[3 * r + m], (gp[m] - gm[m]) / (2 * h), 1e-5 * (1 + std::abs(H[3 * r + m])));
  }
  // The closed form of one term: psi(z) = ((tau - z) / tau)^2 below tau, 0 above.
  double first, second;
  const double tau = hcs::DeterminantPenaltyTarget;
  EXPECT_DOUBLE_EQ(hcs::DeterminantPenaltyTerm(-tau, first, second), 4.0);
  EXPECT_DOUBLE_EQ(first, -4.0 / tau);
  EXPECT_DOUBLE_EQ(second, 2.0 / (tau * tau));
  EXPECT_EQ(hcs::DeterminantPenaltyTerm(tau, first, second), 0.0);
  EXPECT_EQ(first, 0.0);
  // Below the floor: the tangent line of the quadratic at the floor.
  const double floor = hcs::DeterminantPenaltyFloor;
  const double R = (tau - floor) / tau;
  double floorFirst, floorSecond;
  const double atFloor = hcs::DeterminantPenaltyTerm(floor, floorFirst, floorSecond);
  EXPECT_NEAR(atFloor, R * R, 1e-12 * R * R);
  EXPECT_NEAR(hcs::DeterminantPenaltyTerm(floor - 3.0, first, second),
    atFloor - 3.0 * floorFirst,
    1e-12 * R * R);
  EXPECT_DOUBLE_EQ(first, floorFirst);
  EXPECT_EQ(second, 0.0);
}

TEST(DeterminantPenalty, ObjectiveAndStencilCarryThePenalty)
{
  // Orders 2 and 3: at order 4 the coefficients of a tangled cell carry the rounding of the
  // samples amplified by about 1e9 (SampleAmplification), which finite differences of the
  // values cannot resolve; the coefficient gradients are checked at order 4 above.
  for (int p : { 2, 3 })
  {
    SCOPED_TRACE("order " + std::to_string(p));
    const hcs::SmoothingMesh mesh = TangledCube(p, false, 31u, 0.15);
    const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
    hcs::LocalObjective plain(mesh, topology, mesh.Points.data(), nullptr);
    hcs::LocalObjective penalised(mesh, topology, mesh.Points.data(), nullptr);
    std::vector<double> scales(static_cast<std::size_t>(mesh.NumberOfCells()));
    for (std::size_t c = 0; c < scales.size(); ++c)
      scales[c] =
        hcs::DeterminantPenaltyScale(*topology.CellReference[c], topology.CellReferenceMeasure[c]);
    penalised.SetCellPenaltyScales(scales.data());
    plain.SetDelta(1e-3);
    penalised.SetDelta(1e-3);
    int checked = 0;
    for (long long n = 0; n < mesh.NumberOfNodes(); n += 7)
    {
      const double* x0 = mesh.Points.data() + 3 * n;
      double x[3] = { x0[0] + 0.004, x0[1] - 0.003, x0[2] + 0.002 };
      // The penalties of the node's cells alone, and their derivatives.
      const auto penalty = [&](const double* y, double* g, double* H)
      {
        double sum = 0.0;
        for (long long k = topology.NodeCellOffsets[n]; k < topology.NodeCellOffsets[n + 1]; ++k)
          sum += penalised.CellPenalty(topology.NodeCells[k], topology.NodeLocalIndex[k], y, g, H);
        return sum;
      };
      double gp[3] = { 0, 0, 0 }, Hp[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
      const double extra = penalty(x, gp, Hp);
      double largestH = 1.0;
      for (double v : Hp)
        largestH = std::max(largestH, std::abs(v));
      const double value = penalised.Value(n, x);
      EXPECT_NEAR(value, plain.Value(n, x) + extra, 1e-10 * (1 + value));
      checked += extra > 0.0 ? 1 : 0;
      // The penalty is piecewise quadratic in x: central differences are exact but across a
      // change of its active set (a coefficient crossing tau or the floor within the step), so the
      // Hessian is compared with differences of the gradient over a much smaller step.
      const double h = 1e-5;
      double g0[3], H0[9], g[3], H[9], gs[3], Hs[9];
      plain.Derivatives(n, x, g0, H0);
      penalised.Derivatives(n, x, g, H);
      const hcs::NodeStencil stencil(penalised, n, x0);
      // (the stencil extrapolates the coefficients from x0: rounding amplified as above)
      EXPECT_NEAR(stencil.Value(x), value, 1e-6 * (1 + value));
      stencil.Derivatives(x, gs, Hs);
      for (int r = 0; r < 3; ++r)
      {
        double xp[3] = { x[0], x[1], x[2] }, xm[3] = { x[0], x[1], x[2] };
        xp[r] += h;
        xm[r] -= h;
        const double fd = (penalty(xp, nullptr, nullptr) - penalty(xm, nullptr, nullptr)) / (2 * h);
        EXPECT_NEAR(gp[r], fd, 1e-3 * (1 + std::abs(gp[r])));
        EXPECT_NEAR(g[r] - g0[r], gp[r], 1e-9 * (1 + std::abs(g[r])));
        EXPECT_NEAR(gs[r], g[r], 1e-5 * (1 + std::abs(g[r])));
        double gPlus[3] = { 0, 0, 0 }, gMinus[3] = { 0, 0, 0 }, scratch[9] = {};
        const double hh = 1e-7;
        double xpp[3] = { x[0], x[1], x[2] }, xmm[3] = { x[0], x[1], x[2] };
        xpp[r] += hh;
        xmm[r] -= hh;
        penalty(xpp, gPlus, scratch);
        penalty(xmm, gMinus, scratch);
        for (int m = 0; m < 3; ++m)
        {
          EXPECT_NEAR(Hp[3 * r + m], (gPlus[m] - gMinus[m]) / (2 * hh), 1e-3 * largestH);
          EXPECT_NEAR(
            H[3 * r + m] - H0[3 * r + m], Hp[3 * r + m], 1e-9 * (1 + std::abs(H[3 * r + m])));
          EXPECT_NEAR(Hs[3 * r + m], H[3 * r + m], 1e-5 * (1 + std::abs(H[3 * r + m])));
        }
      }
    }
    EXPECT_GT(checked, 0) << "no node touched a penalised coefficient";
  }
}

} // namespace

namespace
{
TEST(DeterminantPenalty, TurnsOnOnlyAfterTheUntanglingStalls)
{
  // Falling counts never turn it on; a count that stays at its best for
  // DeterminantPenaltyStallSweeps sweeps does, and it stays on.
  hcs::UntanglingStall falling;
  for (long long inverted : { 16, 14, 13, 12, 10, 9, 8, 0, 0, 0 })
  {
    falling.Note(inverted);
    EXPECT_FALSE(falling.Penalise()) << inverted;
  }
  hcs::UntanglingStall stalled;
  stalled.Note(8);
  stalled.Note(5);
  for (int k = 1; k < hcs::DeterminantPenaltyStallSweeps; ++k)
  {
    stalled.Note(5);
    EXPECT_FALSE(stalled.Penalise());
  }
  stalled.Note(6);
  EXPECT_TRUE(stalled.Penalise());
  stalled.Note(4);
  EXPECT_TRUE(stalled.Penalise());
}
} // namespace
