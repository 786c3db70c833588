#include "hcsStepGuard.h"

#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <algorithm>

namespace hcs
{

namespace
{
// Largest element: a Lagrange hexahedron of the highest order, 3 coordinates per node.
constexpr int MaximumElementCoordinates = 3 * MaximumElementNodeCount;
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
{
  for (int k = 0; k < Count_; ++k)
  {
    const auto cell =
      static_cast<std::size_t>(Topology_.NodeCells[static_cast<std::size_t>(First_ + k)]);
    InvalidBefore_ += States_.Valid[cell] != 0 ? 0 : 1;
  }
  LastValid_.resize(static_cast<std::size_t>(Count_));
  LastQuality_.resize(static_cast<std::size_t>(Count_));
}

bool StepGuard::Evaluate(const double x[3], bool enforce) const
{
  unsigned char* valid = LastValid_.data();
  double* quality = LastQuality_.data();
  double y[3];
  Objective_.ToElementCoordinates(x, y);
  double X[MaximumElementCoordinates];
  int invalid = 0;
  for (int k = 0; k < Count_; ++k)
  {
    const auto slot = static_cast<std::size_t>(First_ + k);
    const long long cell = Topology_.NodeCells[slot];
    Objective_.GatherCell(cell, Topology_.NodeLocalIndex[slot], y, X);
    const double q = ProvedQuality(*Topology_.CellReference[static_cast<std::size_t>(cell)], X);
    valid[k] = q > 0.0 ? 1 : 0;
    quality[k] = q;
    invalid += valid[k] != 0 ? 0 : 1;
    if (enforce && Guarded())
    {
      // A valid neighbourhood stays valid, and no cell drops below the floor (or below itself
      // when it already is below the floor).
      const double before = States_.Quality[static_cast<std::size_t>(cell)];
      if (valid[k] == 0 || q < std::min(Rules_.QualityFloor, before))
      {
        return false;
      }
    }
  }
  return !enforce || Guarded() || invalid <= InvalidBefore_;
}

bool StepGuard::Admits(const double x[3]) const
{
  HaveLast_ = Evaluate(x, true);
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
  for (int k = 0; k < Count_; ++k)
  {
    const auto cell =
      static_cast<std::size_t>(Topology_.NodeCells[static_cast<std::size_t>(First_ + k)]);
    States_.Valid[cell] = LastValid_[static_cast<std::size_t>(k)];
    States_.Quality[cell] = LastQuality_[static_cast<std::size_t>(k)];
  }
}

} // namespace hcs
