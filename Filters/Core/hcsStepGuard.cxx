#include "hcsStepGuard.h"

#include "hcsCellCertificateCache.h"
#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <algorithm>

namespace hcs
{

namespace
{
// Largest element: a Lagrange hexahedron of the highest order, 3 coordinates per node.
constexpr int MaximumElementCoordinates = 3 * MaximumElementNodeCount;

// Trials certify with a small subdivision budget, the states the guard keeps with the full one
// (Commit). Safe: the subdivision is deterministic and stops at its budget, so a cell proved
// valid (or found inverted) within the small budget gets the same verdict with the full one;
// only "undecided" can change, to valid, which rejects a trial the full budget would admit but
// never admits one it would reject. Why: an undecided or barely valid curved cell otherwise
// pays thousands of subdomains on every trial around it.
ValidityOptions TrialValidity()
{
  ValidityOptions options;
  options.MaximumSubdomains = 128;
  return options;
}
} // namespace

StepGuard::StepGuard(const LocalObjective& objective,
  const SmoothingTopology& topology,
  CellStates& states,
  const GuardRules& rules,
  long long node)
  : Objective_(objective)
  , Topology_(topology)
  , States_(states)
  , Rules_(rules)
  , First_(topology.NodeCellOffsets[static_cast<std::size_t>(node)])
  , Count_(static_cast<int>(topology.NodeCellOffsets[static_cast<std::size_t>(node) + 1] - First_))
  , Node_(node)
{
  for (int k = 0; k < Count_; ++k)
  {
    const auto cell =
      static_cast<std::size_t>(Topology_.NodeCells[static_cast<std::size_t>(First_ + k)]);
    InvalidBefore_ += States_.Valid[cell] != 0 ? 0 : 1;
  }
  LastValid_.resize(static_cast<std::size_t>(Count_));
  LastQuality_.resize(static_cast<std::size_t>(Count_));
  LastUndecided_.resize(static_cast<std::size_t>(Count_));
}

bool StepGuard::Prove(int k, const double* y, const ValidityOptions& options) const
{
  const auto slot = static_cast<std::size_t>(First_ + k);
  const long long cell = Topology_.NodeCells[slot];
  const int a = Topology_.NodeLocalIndex[slot];
  const ReferenceElement& ref = *Topology_.CellReference[static_cast<std::size_t>(cell)];
  const CellJacobianCache* jacobians = Objective_.JacobianCache();
  const CellCertificateCache* certificates = Objective_.CertificateCache();
  double q = 0.0;
  bool undecided = false;
  if (jacobians != nullptr && certificates != nullptr && certificates->Covers(cell))
  {
    // Lagrange cells: from their stored Jacobians plus the node's rank-one change.
    const CellProof proof = ProveCachedCell(
      *jacobians, *certificates, ref, cell, a, Node_, y, Objective_.Coordinates(), options);
    q = proof.Quality;
    undecided = proof.Verdict == JacobianVerdict::Undecided;
  }
  else
  {
    double X[MaximumElementCoordinates];
    Objective_.GatherCell(cell, a, y, X);
    q = ProvedQuality(ref, X);
  }
  LastValid_[static_cast<std::size_t>(k)] = q > 0.0 ? 1 : 0;
  LastQuality_[static_cast<std::size_t>(k)] = q;
  LastUndecided_[static_cast<std::size_t>(k)] = undecided ? 1 : 0;
  return q > 0.0;
}

bool StepGuard::Evaluate(const double x[3], bool enforce) const
{
  double y[3];
  Objective_.ToElementCoordinates(x, y);
  const ValidityOptions options = enforce ? TrialValidity() : ValidityOptions{};
  int invalid = 0;
  for (int k = 0; k < Count_; ++k)
  {
    const bool valid = Prove(k, y, options);
    invalid += valid ? 0 : 1;
    if (enforce && Guarded())
    {
      // A valid neighbourhood stays valid, and no cell drops below the floor (or below itself
      // when it already is below the floor).
      const long long cell = Topology_.NodeCells[static_cast<std::size_t>(First_ + k)];
      const double before = States_.Quality[static_cast<std::size_t>(cell)];
      if (!valid ||
          LastQuality_[static_cast<std::size_t>(k)] < std::min(Rules_.QualityFloor, before))
      {
        return false;
      }
    }
  }
  return !enforce || Guarded() || invalid <= InvalidBefore_;
}

bool StepGuard::Admits(const double x[3], const double* parameters) const
{
  HaveLast_ = (Order_ == nullptr || (parameters != nullptr && Order_->Admits(parameters))) &&
              Evaluate(x, true);
  if (!HaveLast_)
  {
    ++Rejections_;
    return false;
  }
  std::copy(x, x + 3, Last_);
  return true;
}

void StepGuard::Commit(const double x[3])
{
  if (!HaveLast_ || x[0] != Last_[0] || x[1] != Last_[1] || x[2] != Last_[2])
  {
    Evaluate(x, false); // the states must describe x, whatever it is
  }
  else
  {
    // The admitted trial's cells left undecided by the trial budget get the full one.
    double y[3];
    Objective_.ToElementCoordinates(x, y);
    for (int k = 0; k < Count_; ++k)
    {
      if (LastUndecided_[static_cast<std::size_t>(k)] != 0)
      {
        Prove(k, y, ValidityOptions{});
      }
    }
  }
  for (int k = 0; k < Count_; ++k)
  {
    const auto cell =
      static_cast<std::size_t>(Topology_.NodeCells[static_cast<std::size_t>(First_ + k)]);
    States_.Valid[cell] = LastValid_[static_cast<std::size_t>(k)];
    States_.Quality[cell] = LastQuality_[static_cast<std::size_t>(k)];
  }
}

} // namespace hcs
