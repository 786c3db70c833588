// The stored certificate Jacobians of Lagrange cells (hcsCellCertificateCache.h) against the
// direct computation from gathered coordinates:
// - the lattice samples of det J with one node at a trial position equal
//   JacobianValidity::Samples of the gathered element, after other nodes moved (rank-one
//   updates) and after many moves (recomputation), for hexahedra and tetrahedra of orders 2-4;
// - ProveCachedCell gives ProvedQuality() and the certificate's verdict of the gathered
//   element, on meshes tangled enough to have inverted and curved cells;
// - the step guard at order 4 (stored Jacobians, small subdivision budget for trials) admits
//   only trials that the direct certificate with the full budget proves (every cell valid, none
//   below the floor), and the states it commits are the direct ones.
#include "hcsHighOrderTestModels.h"

#include "hcsCellCertificateCache.h"
#include "hcsCellJacobianCache.h"
#include "hcsDegreeElevation.h"
#include "hcsDistortion.h"
#include "hcsJacobianValidity.h"
#include "hcsLocalObjective.h"
#include "hcsStepGuard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace
{
using namespace hcs_highorder_test;

hcs::SmoothingMesh Elevated(const hcs::SmoothingMesh& linear, int p)
{
  hcs::DegreeElevationOptions options;
  options.Order = p;
  hcs::DegreeElevationResult result = hcs::ElevateDegree(linear, CubeModel(), options);
  EXPECT_TRUE(result.Message.empty()) << result.Message;
  return result.Mesh;
}

// The coordinates of cell c with its local node a replaced by y.
std::vector<double> Gather(const hcs::SmoothingMesh& mesh, long long c, int a, const double* y)
{
  std::vector<double> X;
  for (long long i = mesh.CellOffsets[c]; i < mesh.CellOffsets[c + 1]; ++i)
  {
    const double* p =
      i - mesh.CellOffsets[c] == a ? y : mesh.Points.data() + 3 * mesh.CellConnectivity[i];
    X.insert(X.end(), p, p + 3);
  }
  return X;
}

TEST(CellCertificateCache, StoredJacobiansGiveTheDirectSamplesAndProof)
{
  std::mt19937 rng(5);
  for (const bool tetrahedra : { false, true })
  {
    for (int p = 2; p <= 4; ++p)
    {
      SCOPED_TRACE(
        std::string(tetrahedra ? "tetrahedra" : "hexahedra") + " order " + std::to_string(p));
      hcs::SmoothingMesh mesh = Elevated(hcs_test::MakeCubeMesh(2, tetrahedra), p);
      const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
      const hcs::CellJacobianCache jacobians(mesh, topology, 3);
      const hcs::CellCertificateCache certificates(mesh, topology, 3);
      ASSERT_FALSE(certificates.Empty());
      // Moves of a third of the node spacing: some cells fold, most are curved.
      const double spacing = 0.5 / p;
      std::uniform_real_distribution<double> noise(-spacing / 3, spacing / 3);
      std::uniform_int_distribution<long long> pick(0, mesh.NumberOfNodes() - 1);
      int inverted = 0, valid = 0;
      for (int round = 0; round < 300; ++round)
      {
        const long long moved = pick(rng);
        for (int k = 0; k < 3; ++k)
          mesh.Points[3 * moved + k] += noise(rng);
        const long long n = pick(rng);
        double y[3];
        for (int k = 0; k < 3; ++k)
          y[k] = mesh.Points[3 * n + k] + noise(rng);
        for (long long s = topology.NodeCellOffsets[n]; s < topology.NodeCellOffsets[n + 1]; ++s)
        {
          const long long c = topology.NodeCells[s];
          const int a = topology.NodeLocalIndex[s];
          ASSERT_TRUE(certificates.Covers(c));
          const hcs::ReferenceElement& ref = *topology.CellReference[c];
          const hcs::JacobianValidity& validity = hcs::JacobianValidity::Get(ref.Type(), p);
          const std::vector<double> X = Gather(mesh, c, a, y);
          std::vector<double> direct(validity.NumberOfSamples()), stored(direct.size());
          validity.Samples(X.data(), direct.data());
          certificates.Samples(c, a, y, mesh.Points.data(), stored.data());
          double scale = 0.0;
          for (const double v : direct)
            scale = std::max(scale, std::abs(v));
          for (std::size_t k = 0; k < direct.size(); ++k)
            ASSERT_NEAR(stored[k], direct[k], 1e-12 * scale) << "round " << round << " point " << k;
          const hcs::CellProof proof = hcs::ProveCachedCell(
            jacobians, certificates, ref, c, a, n, y, mesh.Points.data(), hcs::ValidityOptions{});
          const double quality = hcs::ProvedQuality(ref, X.data());
          ASSERT_NEAR(proof.Quality, quality, 1e-11) << "round " << round;
          const bool positive = hcs::ElementMinimumDeterminant(ref, X.data()) > 0.0;
          const hcs::JacobianVerdict verdict =
            positive ? validity.Certify(X.data()).Verdict : hcs::JacobianVerdict::Inverted;
          ASSERT_EQ(static_cast<int>(proof.Verdict), static_cast<int>(verdict))
            << "round " << round;
          inverted += verdict == hcs::JacobianVerdict::Inverted ? 1 : 0;
          valid += verdict == hcs::JacobianVerdict::Valid ? 1 : 0;
        }
      }
      // Both outcomes were compared.
      EXPECT_GT(inverted, 0);
      EXPECT_GT(valid, 0);
    }
  }
}

TEST(CellCertificateCache, StepGuardAtOrderFourAdmitsOnlyWhatTheFullCertificateProves)
{
  const int p = 4;
  hcs::SmoothingMesh mesh = Elevated(hcs_test::MakeCubeMesh(2, false), p);
  const double spacing = 0.5 / p;
  hcs_test::RandomizeOnEntities(mesh, CubeModel(), spacing, 0.05, 0.05, 0.05, 3u);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  const hcs::LocalObjective objective(mesh, topology, mesh.Points.data(), nullptr);
  ASSERT_NE(objective.CertificateCache(), nullptr);
  auto direct = [&](long long c, int a, const double* y)
  {
    const std::vector<double> X = Gather(mesh, c, a, y);
    return hcs::ProvedQuality(*topology.CellReference[c], X.data());
  };
  hcs::CellStates states;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    states.Quality.push_back(direct(c, -1, nullptr));
    states.Valid.push_back(states.Quality.back() > 0.0 ? 1 : 0);
    ASSERT_EQ(states.Valid.back(), 1) << "the distorted mesh must be valid";
  }
  hcs::GuardRules rules;
  rules.QualityFloor = *std::min_element(states.Quality.begin(), states.Quality.end());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> noise(-0.7 * spacing, 0.7 * spacing);
  std::uniform_int_distribution<long long> pick(0, mesh.NumberOfNodes() - 1);
  int admitted = 0, refused = 0;
  for (int round = 0; round < 400; ++round)
  {
    const long long n = pick(rng);
    double x[3];
    for (int k = 0; k < 3; ++k)
      x[k] = mesh.Points[3 * n + k] + noise(rng) * (round % 2 ? 1.0 : 0.2);
    bool provable = true;
    for (long long s = topology.NodeCellOffsets[n]; s < topology.NodeCellOffsets[n + 1]; ++s)
    {
      const long long c = topology.NodeCells[s];
      const double q = direct(c, topology.NodeLocalIndex[s], x);
      provable = provable && q > 0.0 && q >= std::min(rules.QualityFloor, states.Quality[c]);
    }
    hcs::StepGuard guard(objective, topology, states, rules, n);
    ASSERT_TRUE(guard.Guarded());
    if (!guard.Admits(x))
    {
      ++refused;
      continue;
    }
    ASSERT_TRUE(provable) << "round " << round << ": a trial the full certificate refuses";
    ++admitted;
    guard.Commit(x);
    std::copy(x, x + 3, mesh.Points.data() + 3 * n);
    for (long long s = topology.NodeCellOffsets[n]; s < topology.NodeCellOffsets[n + 1]; ++s)
    {
      const long long c = topology.NodeCells[s];
      ASSERT_EQ(states.Valid[c], 1);
      ASSERT_NEAR(states.Quality[c], direct(c, -1, nullptr), 1e-11);
    }
  }
  EXPECT_GT(admitted, 0);
  EXPECT_GT(refused, 0);
}

} // namespace
