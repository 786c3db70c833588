// The local objective f_v of one node (Eq. 7) prepared for the many evaluations of one visit.
//
// Why: a visit evaluates f_v and its derivatives at a handful of trial positions x of ONE node
// while every other node stays put. Moving node a by d = x - x0 changes the Jacobian at
// quadrature point q of each of its cells by the rank-one matrix d b^T (b = b_{q,a}, the node's
// ideal-coordinate gradient), so with S0 = S(x0):
//   det S(x)   = det S0 + c . d                 c = cof(S0) b   (matrix determinant lemma)
//   |S(x)|^2   = |S0|^2 + 2 (S0 b) . d + |b|^2 |d|^2
//   S(x) b     = S0 b + |b|^2 d.
// These nine numbers per (cell, quadrature point), computed once per visit, are all f_v and its
// xyz gradient and Hessian need (hcsDistortion.h gives the closed forms in s = S b, c, F =
// |S|^2): a trial costs a few dozen flops per term instead of gathering the cell and forming
// S, and no 3 x 3 matrix is built after the set-up. d is taken from x0 (not from the origin),
// so nothing cancels when the mesh is far from the origin.
//
// Lagrange cells the certificate does not prove valid add their untangling penalty
// (hcsDeterminantPenalty.h): affine coefficients of det J in the node's displacement, set up once.
//
// Lagrange cells add their node samples as terms of the same form
// (ReferenceElement::SampleWeight); their S come from the objective's stored Jacobians
// (hcsCellJacobianCache.h), one rank-one correction per point instead of a sum over the nodes.
//
// The values equal LocalObjective's up to rounding (tested against it and against finite
// differences). No heap allocation for up to InlineTerms terms (a hexahedral node has 8 x 16,
// a tetrahedral node a few dozen); more (high valence, high order) fall back to one allocation.
#pragma once

#include "hcsLocalObjective.h"

#include <array>
#include <vector>

namespace hcs
{

class CellJacobianCache;
class ReferenceElement;

class NodeStencil
{
public:
  /// Terms of node `node` of `objective` (at its current per-cell deltas and working coordinates)
  /// with the node at xyz position x0. The objective and its coordinates must not change while the
  /// stencil is used.
  NodeStencil(const LocalObjective& objective, long long node, const double x0[3]);

  /// f_v with the node at xyz position x (== LocalObjective::Value up to rounding).
  double Value(const double x[3]) const;

  /// f_v, its xyz gradient (3) and xyz Hessian (3x3 row-major) at x.
  double Derivatives(const double x[3], double gradient[3], double hessian[9]) const;

  long long Node() const { return Node_; }
  int NumberOfTerms() const { return Count_; }

  /// Terms stored without allocation.
  static constexpr int InlineTerms = 192;

private:
  struct Term
  {
    double Sigma0; // det S0
    double C[3];   // cof(S0) b = d det S / dx
    double F0;     // |S0|^2
    double S0b[3]; // S0 b
    double BB;     // |b|^2
    double Weight; // W_q
    double Root0;  // h(det S0)^(-1/3) (0 when h = 0)
    double InvH0;  // 1 / h(det S0) (0 when h = 0)
    double Delta;  // the cell's delta (LocalObjective::CellDelta)
    double FourDeltaSquared;
  };
  const Term* Terms() const { return Overflow_.empty() ? Inline_.data() : Overflow_.data(); }
  template<int N>
  void Build(const LocalObjective& objective, const double* y0);
  // One cell around the node, as every Add*Terms reads it.
  struct CellView
  {
    const long long* Nodes;    // the cell's nodes (VTK order)
    int A;                     // the stencil's node among them
    const double* Coordinates; // the working coordinates, element coordinates
    const double* Y0;          // x0 in element coordinates
    double Delta;              // the cell's delta
  };
  template<int N, int K>
  Term* AddCellTerms(const ReferenceElement& ref, const CellView& cell, Term* term) const;
  template<int N>
  Term* AddStoredCellTerms(const CellJacobianCache& cache,
    long long cellId,
    const CellView& cell,
    Term* term) const;
  template<int N>
  Term* AddSampleTerms(const ReferenceElement& ref, const CellView& cell, Term* term) const;
  template<int N>
  void SetTerm(const double* S, const double* b, double weight, double delta, Term& term) const;
  template<int N>
  bool Factor(const Term& term, double sigma, bool derivatives, double& P, double& dP, double& d2P)
    const;
  // General: the element objective's exponent is not 2 (DistortionPenalty instead of e^2 / 2).
  template<int N, bool General>
  double ValueImpl(const double* d) const;
  template<int N, bool General>
  double DerivativesImpl(const double* d, double* g, double* H) const;

  // The penalties' set-up and their value at d (gradient and Hessian added when g != null).
  void AddPenalties(const LocalObjective& objective, const double* y0);
  double Penalty(const double* d, double* g, double* H) const;

  const LocalObjective* Objective_;
  long long Node_;
  int Dimension_;
  int Count_ = 0;
  double Y0_[3] = { 0, 0, 0 }; // x0 in element coordinates
  double Exponent_ = 2.0;
  std::array<Term, InlineTerms> Inline_;
  std::vector<Term> Overflow_;
  // The untangling penalties of the cells around the node (hcsDeterminantPenalty.h): the
  // normalised Bezier coefficients of det J at x0 and their gradients in d, all cells
  // concatenated; empty for the cells the certificate proves valid and for linear meshes.
  std::vector<double> PenaltyZ_;
  std::vector<double> PenaltyC_;
};

} // namespace hcs
