#include "hcsRegularization.h"

#include <algorithm>
#include <cmath>

namespace hcs
{

double RegularizedDeterminant(double sigma, double delta)
{
  return RegularizedDeterminantDerivatives(sigma, delta, nullptr, nullptr, nullptr);
}

double RegularizedDeterminantDerivatives(double sigma,
  double delta,
  double* dh,
  double* d2h,
  double* r)
{
  const double d2 = delta * delta;
  const double root = std::sqrt(sigma * sigma + 4.0 * d2);
  // (sigma + root) / 2 loses every digit when sigma << -delta; multiplying by the conjugate
  // gives the same value as 2 delta^2 / (root - sigma) without cancellation.
  const double h =
    sigma >= 0.0 ? 0.5 * (sigma + root) : (root > 0.0 ? 2.0 * d2 / (root - sigma) : 0.0);
  if (r)
  {
    *r = root;
  }
  if (root == 0.0)
  {
    // delta = 0 and sigma = 0: h is not differentiable there; report the one-sided limits of
    // h = max(sigma, 0) from the valid side.
    if (dh)
    {
      *dh = 1.0;
    }
    if (d2h)
    {
      *d2h = 0.0;
    }
    return 0.0;
  }
  if (dh)
  {
    // h' = (1 + sigma / root) / 2 = h / root (also without cancellation).
    *dh = h / root;
  }
  if (d2h)
  {
    *d2h = 2.0 * d2 / (root * root * root);
  }
  return h;
}

double AutomaticDelta(double minimumDeterminant,
  double referenceDeterminant,
  const AutomaticDeltaOptions& options)
{
  const double reference = referenceDeterminant > 0.0 ? referenceDeterminant : 1.0;
  const double m = minimumDeterminant / reference;
  const double eps = options.Epsilon;
  double relative = 0.0;
  if (m < eps)
  {
    relative = std::sqrt(eps * (eps - m));
  }
  relative = std::max(relative, options.MinimumDelta);
  return reference * relative;
}

double AutomaticRelativeDelta(double minimumRelativeDeterminant,
  bool tangled,
  const AutomaticDeltaOptions& options)
{
  if (!tangled)
  {
    return options.MinimumDelta;
  }
  const double eps = options.Epsilon;
  const double gap = std::max(eps - minimumRelativeDeterminant, 0.0);
  return std::max(std::sqrt(eps * gap), options.MinimumDelta);
}

} // namespace hcs
