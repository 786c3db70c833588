// The untangling penalty of a Lagrange cell that the validity certificate does not prove valid:
// a one-sided quadratic on the Bernstein-Bezier coefficients of its Jacobian determinant.
//
// Why: the objective of an order-p cell samples det S at its quadrature points and nodes, the
// certificate (hcsJacobianValidity.h) looks at the whole cell. A cell can be positive at every
// sample of the objective and negative between them: the objective has no gradient that would
// remove the fold, and the step guard rightly refuses to call the cell valid. One extra sample
// at the fold (the fold's witness, hcsLagrangeFoldWitness.h) mends orders 2 and 3; at order 4
// the determinant has degree 11 per direction and its fold moves from one point to the next as
// the nodes move (theory-high-order.md, section 6). The Bezier coefficients b_k see the whole
// cell at once: they bound det J from below (a convex combination of them at every point), so a
// cell whose coefficients are all positive is proved valid at the root of the certificate, and
// driving them up is driving the cell towards a proof. For such a cell the objective gains
//   P = sum_k psi(b_k / s),   psi(z) = ((tau - z) / tau)^2 for z < tau, 0 otherwise
// (continued linearly below DeterminantPenaltyFloor: DeterminantPenaltyTerm),
// with s = DeterminantPenaltyScale (det J of the ideal-shaped cell of the cell's reference
// measure, so z = 1 for that cell: scale-free, and collapsing a cell raises P) and
// tau = DeterminantPenaltyTarget. A cell proved valid has no penalty: its objective is the
// paper's (the smoother chooses the penalised cells before each sweep, as it chooses the rules,
// and only once the paper's objective has stalled: UntanglingStall).
//
// Derivatives are exact. Moving node a by d changes the Jacobian at lattice point k by the
// rank-one matrix d g_{k,a}^T, so det J_k(d) = det J_k + (cof(J_k) g_{k,a}) . d is affine in d
// (matrix determinant lemma), and so is every coefficient, a fixed linear map M of the samples:
//   z_k(d) = z_k + c_k . d,   c_k = M (cof(J) g_a)_k / s,
//   grad P = sum_k psi'(z_k) c_k,   Hess P = sum_k psi''(z_k) c_k c_k^T
// (psi'' jumps at z = tau only). Cost per cell and node: the lattice samples and their
// gradients (stored Jacobians, hcsCellCertificateCache.h: one 3 x 3 cofactor per point), then
// four sample-to-coefficient transforms; a trial then costs (d + 1) flops per coefficient.
// Linear cells never carry it (they have the certificate rules of hcsCertificateRule.h).
#pragma once

#include <vector>

namespace hcs
{

class CellCertificateCache;
class ReferenceElement;

/// tau: the penalty acts on coefficients below this fraction of the ideal-shaped cell's det J.
constexpr double DeterminantPenaltyTarget = 0.1;

/// Sweeps in a row without fewer cells not proved valid after which the smoother turns the
/// penalty on (UntanglingStall).
constexpr int DeterminantPenaltyStallSweeps = 2;

/// When the smoother gives the penalty to its Lagrange cells not proved valid: once the count
/// of such cells has not fallen below its best for DeterminantPenaltyStallSweeps sweeps in a
/// row, and from then on for the rest of the run. Why not from the first sweep: the root
/// coefficients are a loose bound on a rough cell (on the randomised order-4 cubes, cells
/// positive at every sample have coefficients down to -650 times the ideal det J), and there
/// the paper's objective untangles faster on its own (8 inverted cubes -> 1 in 3 sweeps
/// without the penalty, 8 -> 8 with it); the penalty is for the cells that objective leaves
/// (gmsh's order-4 toy block: 16 -> 16 for 29 sweeps without it).
class UntanglingStall
{
public:
  /// The count after a sweep.
  void Note(long long inverted)
  {
    if (Best_ < 0 || inverted < Best_)
    {
      Best_ = inverted;
      Stalled_ = 0;
    }
    else if (inverted > 0 && ++Stalled_ >= DeterminantPenaltyStallSweeps)
    {
      On_ = true;
    }
  }
  bool Penalise() const { return On_; }

private:
  long long Best_ = -1;
  int Stalled_ = 0;
  bool On_ = false;
};

/// Below this z the penalty grows linearly instead of quadratically (DeterminantPenaltyTerm).
constexpr double DeterminantPenaltyFloor = -1.0;

/// psi(z) of the header and its first and second derivatives, continued linearly (with its
/// slope) below DeterminantPenaltyFloor. Why: a rough cell has coefficients far below its values
/// (down to -650, see UntanglingStall); squared, those few would outweigh the coefficients near
/// a fold and the rest of the objective, so below the floor each pulls with a bounded force.
inline double DeterminantPenaltyTerm(double z, double& first, double& second)
{
  if (!(z < DeterminantPenaltyTarget))
  {
    first = 0.0;
    second = 0.0;
    return 0.0;
  }
  constexpr double inverse = 1.0 / DeterminantPenaltyTarget;
  constexpr double R = (DeterminantPenaltyTarget - DeterminantPenaltyFloor) * inverse;
  const double r = (DeterminantPenaltyTarget - z) * inverse;
  if (r > R)
  {
    first = -2.0 * R * inverse;
    second = 0.0;
    return R * (2.0 * r - R);
  }
  first = -2.0 * r * inverse;
  second = 2.0 * inverse * inverse;
  return r * r;
}

/// s of the header for a Lagrange cell of `ref` whose target det S is referenceMeasure
/// (SmoothingTopology::CellReferenceMeasure): |det D(phi_I)| times it, det J in master units.
double DeterminantPenaltyScale(const ReferenceElement& ref, double referenceMeasure);

/// The normalised coefficients z_k = b_k / scale of det J (sign-corrected, master units) of a
/// Lagrange cell of `ref` with its local node a at y (a < 0: no node replaced) and the other
/// nodes at `coordinates` (dimension doubles per mesh node; `nodes`: the cell's mesh nodes), and,
/// when gradients is not null and a >= 0, dz_k/dy (dimension doubles per k). From the stored
/// lattice Jacobians when `cache` covers the cell, else from the coordinates. Returns the number
/// of coefficients (0 when ref is linear or not of the coordinates' dimension).
int DeterminantPenaltyCoefficients(const ReferenceElement& ref,
  const CellCertificateCache* cache,
  long long cell,
  const long long* nodes,
  int a,
  const double* y,
  const double* coordinates,
  int dimension,
  double scale,
  std::vector<double>& z,
  std::vector<double>* gradients);

/// P at displacement d of the coefficients z_k + c_k . d (c: dimension doubles per k, may be
/// null when d is 0), and when g is not null its gradient and Hessian in d, ADDED to g
/// (dimension) and H (dimension^2, row-major).
double DeterminantPenaltyAt(const double* z,
  const double* c,
  int count,
  int dimension,
  const double* d,
  double* g,
  double* H);

} // namespace hcs
