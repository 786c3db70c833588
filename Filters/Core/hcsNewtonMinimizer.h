// A few safeguarded Newton iterations for a smooth function of 1, 2 or 3 unknowns whose values
// are mapped to a point in space: the inner solver of every node visit.
//
// Why this shape: one node visit minimises f_v(x(q)) where q is xyz, (u,v) or t. The visit does
// not need the exact minimiser (the Gauss-Seidel sweep iterates), only a guaranteed decrease at
// low cost, so the loop is
//   1. Newton direction with the Hessian made positive definite (eigenvalues replaced by their
//      absolute values, floored relative to the largest one): a descent direction even where f
//      is not convex, which is common on tangled meshes;
//   2. a cap on the step so the node moves at most about one local element size per iteration
//      (the quadratic model is not trusted further, and on a periodic surface a long step would
//      jump across the seam to an unrelated place);
//   3. Armijo backtracking; a trial point outside the parameter domain (edge range, trimmed
//      face), or one the problem does not admit (the validity guard), counts as a failed
//      trial, so the step stays inside;
//   4. if Newton fails, steepest descent with the same backtracking; if that fails too the
//      node stays where it is.
// Everything is fixed-size Eigen: no heap allocation per visit.
#pragma once

#include <Eigen/Dense>

#include <cmath>

namespace hcs
{

struct NewtonOptions
{
  int MaximumIterations = 4;
  /// Stop when an accepted step moves the point by less than this times the local size.
  double StepTolerance = 1e-6;
  /// Armijo sufficient-decrease constant c1 in f(q + a p) <= f(q) + c1 a g.p.
  double ArmijoFactor = 1e-4;
  /// Step halvings before a direction is given up (2^-30 ~ 1e-9 of the first trial).
  int MaximumBacktracks = 30;
  /// Largest xyz step per iteration, in local sizes.
  double MaximumStep = 1.0;
  /// Eigenvalue floor of the modified Hessian, relative to its largest |eigenvalue|.
  double EigenvalueFloor = 1e-8;
};

struct NewtonStatistics
{
  int Iterations = 0;    ///< accepted steps
  int NewtonSteps = 0;   ///< accepted Newton steps
  int GradientSteps = 0; ///< accepted steepest-descent steps
  int Evaluations = 0;   ///< function evaluations (values and derivatives)
};

/// Solves H_mod p = -g where H_mod has the eigenvectors of H and eigenvalues
/// max(|lambda_i|, floor * max|lambda|). Returns false when H carries no usable curvature
/// (zero or non-finite), in which case p is untouched.
template<int K>
bool ModifiedNewtonDirection(const Eigen::Matrix<double, K, K>& H,
  const Eigen::Matrix<double, K, 1>& g,
  double floor,
  Eigen::Matrix<double, K, 1>& p)
{
  if (!H.allFinite() || !g.allFinite())
  {
    return false;
  }
  if constexpr (K == 1)
  {
    const double h = std::abs(H(0, 0));
    if (!(h > 0.0))
    {
      return false;
    }
    p(0) = -g(0) / h;
    return true;
  }
  else
  {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, K, K>> eigen;
    eigen.computeDirect(H);
    Eigen::Matrix<double, K, 1> lambda = eigen.eigenvalues().cwiseAbs();
    const double largest = lambda.maxCoeff();
    if (!(largest > 0.0) || !std::isfinite(largest))
    {
      return false;
    }
    const double smallest = floor * largest;
    for (int i = 0; i < K; ++i)
    {
      lambda(i) = lambda(i) > smallest ? lambda(i) : smallest;
    }
    const auto& V = eigen.eigenvectors();
    p = -(V * (V.transpose() * g).cwiseQuotient(lambda));
    return p.allFinite();
  }
}

/// True when the symmetric matrix H is (numerically) positive definite.
template<int K>
bool IsPositiveDefinite(const Eigen::Matrix<double, K, K>& H)
{
  if (!H.allFinite())
  {
    return false;
  }
  if constexpr (K == 1)
  {
    return H(0, 0) > 0.0;
  }
  else
  {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, K, K>> eigen;
    eigen.computeDirect(H, Eigen::EigenvaluesOnly);
    return eigen.eigenvalues().minCoeff() > 0.0;
  }
}

/// Minimises problem.Value over q starting at q (updated in place), decreasing from `value`
/// (the value at q on entry; updated). Problem provides:
///   static constexpr int Unknowns;
///   bool Normalize(Eigen::Matrix<double,K,1>& q) const;  // wrap periodic, false if outside
///   double Value(const Eigen::Matrix<double,K,1>& q, double x[3]) const;
///   double Derivatives(const Eigen::Matrix<double,K,1>& q, Eigen::Matrix<double,K,1>& g,
///     Eigen::Matrix<double,K,K>& H, Eigen::Matrix<double,3,K>& J, double x[3]) const;
///   void LimitStep(Eigen::Matrix<double,K,1>& p) const;  // e.g. at most half a period
///   bool Admits(const Eigen::Matrix<double,K,1>& q, const double x[3]) const;  // may the
///     point move to q, x (a validity guard)?
/// x receives the mapped point of the final q. Every accepted step strictly decreases value.
template<class Problem>
NewtonStatistics MinimizeNewton(const Problem& problem,
  Eigen::Matrix<double, Problem::Unknowns, 1>& q,
  double& value,
  double x[3],
  double localSize,
  const NewtonOptions& options)
{
  constexpr int K = Problem::Unknowns;
  using Vector = Eigen::Matrix<double, K, 1>;
  NewtonStatistics statistics;
  Vector g;
  Eigen::Matrix<double, K, K> H;
  Eigen::Matrix<double, 3, K> J;
  double xTrial[3];
  const double maximumStep = options.MaximumStep * localSize;

  // Evaluates q + a p; takes it when it is inside the domain and satisfies Armijo.
  // Sets `inside` to whether the trial point was inside the domain.
  auto tryStep =
    [&](const Vector& p, double alpha, double slope, bool& inside, bool& progress) -> bool
  {
    Vector trial = q + alpha * p;
    inside = problem.Normalize(trial);
    if (!inside)
    {
      return false;
    }
    const double trialValue = problem.Value(trial, xTrial);
    ++statistics.Evaluations;
    if (!(std::isfinite(trialValue) && trialValue < value &&
          trialValue <= value + options.ArmijoFactor * alpha * slope))
    {
      return false;
    }
    // The validity guard (hcsStepGuard.h) is asked only about trials the line search would
    // take: a refused one is a failed trial, the step is halved.
    if (!problem.Admits(trial, xTrial))
    {
      return false;
    }
    const double dx[3] = { xTrial[0] - x[0], xTrial[1] - x[1], xTrial[2] - x[2] };
    const double moved = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
    q = trial;
    value = trialValue;
    x[0] = xTrial[0];
    x[1] = xTrial[1];
    x[2] = xTrial[2];
    progress = moved >= options.StepTolerance * localSize;
    return true;
  };

  // Tries q + a p for a = 1, 1/2, ... until the Armijo condition holds inside the domain.
  // When a trial leaves the domain, the same step without one of its components is tried
  // first: at a bound of the parameter rectangle (or a trimming curve roughly aligned with a
  // parameter direction) the node then slides along the bound instead of creeping towards it.
  auto lineSearch = [&](const Vector& p, double slope) -> bool
  {
    double alpha = 1.0;
    bool progress = false;
    for (int k = 0; k <= options.MaximumBacktracks; ++k, alpha *= 0.5)
    {
      bool inside = true;
      if (tryStep(p, alpha, slope, inside, progress))
      {
        return progress;
      }
      if (inside || K == 1)
      {
        continue;
      }
      for (int drop = 0; drop < K; ++drop)
      {
        Vector partial = p;
        partial(drop) = 0.0;
        const double partialSlope = g.dot(partial);
        bool partialInside = true;
        if (partialSlope < 0.0 && tryStep(partial, alpha, partialSlope, partialInside, progress))
        {
          return progress;
        }
      }
    }
    return false;
  };

  // Scales p so that its first-order xyz displacement |J p| is at most `length`.
  auto capStep = [&](Vector& p, double length)
  {
    problem.LimitStep(p);
    const double dx = (J * p).norm();
    if (dx > length && dx > 0.0)
    {
      p *= length / dx;
    }
  };

  for (int iteration = 0; iteration < options.MaximumIterations; ++iteration)
  {
    problem.Derivatives(q, g, H, J, x);
    ++statistics.Evaluations;
    if (!g.allFinite() || g.squaredNorm() == 0.0)
    {
      break;
    }
    const double before = value;
    Vector p;
    bool accepted = false;
    bool progress = false;
    if (ModifiedNewtonDirection<K>(H, g, options.EigenvalueFloor, p))
    {
      // A Newton step below the tolerance means the point is at its local minimum to within
      // that tolerance: stop instead of line-searching on rounding noise (at an optimal mesh
      // this is what almost every visit does, so it sets the cost of the final sweeps).
      if ((J * p).norm() < options.StepTolerance * localSize && IsPositiveDefinite<K>(H))
      {
        break;
      }
      capStep(p, maximumStep);
      const double slope = g.dot(p);
      if (slope < 0.0)
      {
        progress = lineSearch(p, slope);
        accepted = value < before;
        statistics.NewtonSteps += accepted ? 1 : 0;
      }
    }
    if (!accepted)
    {
      // Steepest descent, first trial a quarter of the local size in xyz.
      p = -g;
      const double dx = (J * p).norm();
      if (dx > 0.0)
      {
        p *= 0.25 * localSize / dx;
      }
      capStep(p, maximumStep);
      const double slope = g.dot(p);
      if (slope < 0.0)
      {
        progress = lineSearch(p, slope);
        accepted = value < before;
        statistics.GradientSteps += accepted ? 1 : 0;
      }
    }
    if (!accepted)
    {
      break;
    }
    ++statistics.Iterations;
    if (!progress)
    {
      break;
    }
  }
  return statistics;
}

} // namespace hcs
