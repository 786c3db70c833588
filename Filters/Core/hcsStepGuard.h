// The smoother's validity guarantee, enforced step by step: which trial positions of a node a
// visit may accept.
//
// Why: the objective is an L2 mean of the distortion with a regularised barrier. Minimising it
// can trade the worst cell away for the average (a valid cell gets worse or even folds while its
// neighbours improve), and with a regularization (delta > 0) the barrier at det = 0 is finite.
// So the promise "never worse" cannot come from the objective; it comes from this guard, checked
// on every trial that the line search would accept (Armijo satisfied), on the cells around the
// node, with the validity certificate (hcsJacobianValidity.h):
//   - guarded visit (every cell around the node proved valid at the start): every cell must stay
//     proved valid, and no cell may end below min(QualityFloor, its quality before the visit);
//   - untangling visit (some cell around the node not valid): the number of cells around the
//     node that are not proved valid must not grow.
// A rejected trial is a failed trial: the line search halves the step and tries again. Each
// visit changes only the cells around its node, so the rules give, over the whole run: a mesh
// whose cells are all valid stays valid, the number of inverted cells never grows, and with
// QualityFloor = the input's minimum quality the minimum of a valid input never drops below it.
//
// Cost: one proved-quality evaluation of the cells around the node per trial that passes
// Armijo (not per trial); the per-cell validity and quality are kept in CellStates between
// visits, so a visit starts without evaluating anything.
#pragma once

#include "hcsJacobianValidity.h"
#include "hcsLocalObjective.h"
#include "hcsMeshState.h"
#include "hcsSurfaceOrder.h"

#include <vector>

namespace hcs
{

struct GuardRules
{
  /// Guarded visits keep every cell at or above min(QualityFloor, its quality before).
  double QualityFloor = 0.0;
};

class StepGuard
{
public:
  /// Reads the states of the cells around `node`. All references must outlive the guard.
  StepGuard(const LocalObjective& objective,
    const SmoothingTopology& topology,
    CellStates& states,
    const GuardRules& rules,
    long long node);

  /// True when moving the node to xyz position x keeps the rules. Remembers the states of the
  /// last admitted position. `parameters`: the node's parameters there ((u, v) of a surface
  /// node), which the order check reads; a trial without them is refused when it is set.
  bool Admits(const double x[3], const double* parameters = nullptr) const;

  /// The node was moved to x: stores the states of its cells there.
  void Commit(const double x[3]);

  /// Every cell around the node was proved valid at the start of the visit.
  bool Guarded() const { return InvalidBefore_ == 0; }

  /// A surface node's visit also keeps its boundary facets in order (hcsSurfaceOrder.h): a
  /// trial the check refuses (at the trial's (u, v)) is refused. Not owned; null (the default)
  /// for no check.
  void RequireOrder(const SurfaceOrderCheck* order) { Order_ = order; }

  /// Trials refused since construction.
  int Rejections() const { return Rejections_; }

private:
  // Evaluates the cells at x into LastValid_/LastQuality_. With `enforce` (a trial, certified
  // with a small subdivision budget): false as soon as a rule fails (the buffers are then
  // incomplete).
  bool Evaluate(const double x[3], bool enforce) const;
  // Proves the k-th cell around the node with the node at y (element coordinates) into the
  // buffers; true when proved valid.
  bool Prove(int k, const double* y, const ValidityOptions& options) const;

  const LocalObjective& Objective_;
  const SmoothingTopology& Topology_;
  CellStates& States_;
  GuardRules Rules_;
  long long First_; ///< the node's cells: Topology_.NodeCells[First_, First_ + Count_)
  int Count_;
  long long Node_;
  int InvalidBefore_ = 0;
  const SurfaceOrderCheck* Order_ = nullptr;
  mutable int Rejections_ = 0;
  // The last admitted position and the states there.
  mutable bool HaveLast_ = false;
  mutable double Last_[3] = { 0, 0, 0 };
  mutable std::vector<unsigned char> LastValid_;
  mutable std::vector<double> LastQuality_;
  mutable std::vector<unsigned char> LastUndecided_; ///< undecided within the trial budget
};

} // namespace hcs
