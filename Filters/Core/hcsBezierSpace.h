// Polynomials in Bernstein-Bezier form on a tensor product of simplices (segments, triangles,
// tetrahedra): the algebra behind the element validity certificate (hcsJacobianValidity.h).
//
// Why Bernstein form: a polynomial p = sum_a c_a B_a on a simplex (or a tensor product of
// simplices) is a convex combination of its coefficients at every point, because the Bernstein
// basis functions are non-negative and sum to one. Hence
//     min_a c_a  <=  p(x)  for every x of the domain,
// and the coefficients at the domain's vertices ARE values of p there. When the smallest
// coefficient is not positive but the values are, splitting the domain (de Casteljau: the
// coefficients of p restricted to a child are a fixed linear map of the parent's) tightens the
// bound; it converges to min p quadratically in the child size.
//
// The coefficients are computed from values of p at the domain's lattice points (a / n for the
// multi-indices a of degree n) through the inverse of the Bernstein-Vandermonde matrix, so a
// caller needs only to evaluate p at those points (for the Jacobian determinant of an element:
// one determinant per point). Everything is precomputed per space, factor by factor, and applied
// along one tensor axis at a time: the cost is sum_f N * N_f for N coefficients, not N^2.
#pragma once

#include <vector>

namespace hcs
{

/// One simplex factor of a tensor-product domain: Dimension 1 (the segment [0,1]), 2 (the unit
/// triangle r, s >= 0, r + s <= 1) or 3 (the unit tetrahedron), and the polynomial degree in it
/// (total degree on the simplex).
struct SimplexFactor
{
  int Dimension = 1;
  int Degree = 1;
};

class BezierSpace
{
public:
  /// Up to three factors with a total dimension of at most 3. Examples: a hexahedron's
  /// determinant of tensor degree (2,2,2) is {{1,2},{1,2},{1,2}}; a tetrahedron's of total degree
  /// 3(p-1) is {{3,3(p-1)}}; a prism's is {{2,n},{1,m}}.
  explicit BezierSpace(const std::vector<SimplexFactor>& factors);

  int Dimension() const { return Dimension_; }
  int NumberOfFactors() const { return static_cast<int>(Factors_.size()); }
  const SimplexFactor& Factor(int f) const { return Factors_[static_cast<std::size_t>(f)].Shape; }
  int NumberOfCoefficients() const { return Count_; }

  /// Cartesian coordinates (Dimension doubles, factor after factor) of lattice point k; the
  /// coefficient k belongs to it. Coefficient index: factor 0 varies fastest.
  const double* LatticePoint(int k) const
  {
    return &Points_[static_cast<std::size_t>(k * Dimension_)];
  }

  /// True when lattice point k is a vertex of the domain: its coefficient is the value there.
  bool IsVertex(int k) const { return IsVertex_[static_cast<std::size_t>(k)] != 0; }

  /// True when every coefficient is a value of the polynomial (every lattice point a vertex, or a
  /// single constant coefficient): the samples alone decide the sign.
  bool SamplesAreCoefficients() const { return SamplesAreCoefficients_; }

  /// Bernstein coefficients from the values of p at the lattice points (same indexing).
  /// scratch: at least NumberOfCoefficients() doubles. The arrays may not alias.
  void CoefficientsFromSamples(const double* samples, double* coefficients, double* scratch) const;

  /// Bound of the amplification of sample errors into coefficient errors: the max-row-sum norm
  /// of the sample-to-coefficient map (product over the factors). An error e in the samples
  /// changes a coefficient by at most e times this. Grows quickly with the degree (27 for the
  /// linear hexahedron's (2,2,2), about 1.8e8 for (8,8,8)).
  double SampleAmplification() const { return Amplification_; }

  /// Number of children of one subdivision step of factor f (2, 4 or 8: the segment into
  /// halves, the triangle into 4, the tetrahedron into 8); the other factors are not split.
  /// Splitting one factor at a time lets a caller refine only the directions that need it.
  int NumberOfChildren(int f) const
  {
    return Factors_[static_cast<std::size_t>(f)].NumberOfChildren;
  }

  /// Coefficients of p restricted to child `child` of factor f (the child's own Bernstein form).
  /// The arrays may not alias.
  void ChildCoefficients(int f,
    int child,
    const double* coefficients,
    double* childCoefficients) const;

  /// Coefficients of every child of factor f at once, child after child (NumberOfChildren(f)
  /// blocks of NumberOfCoefficients() doubles): ChildCoefficients() for each child, but a
  /// segment factor is split by de Casteljau's algorithm at 1/2, both halves in one pass
  /// (n(n+1)/2 averages per fiber of degree n instead of 2(n+1)^2 multiply-adds; the adaptive
  /// subdivision of the certificate spends most of its time here). scratch: at least
  /// NumberOfCoefficients() doubles. The arrays may not alias.
  void SplitFactor(int f, const double* coefficients, double* children, double* scratch) const;

  /// The indices of the coefficients that are values at the domain's vertices (IsVertex()).
  const std::vector<int>& Vertices() const { return Vertices_; }

  /// The point of the parent domain (Cartesian) of the point `childPoint` of child `child` of
  /// factor f (both Dimension doubles): ChildCoefficients() describe p at parent(childPoint).
  void ChildPoint(int f, int child, const double* childPoint, double* parentPoint) const;

  /// p at a point of the domain (Cartesian coordinates as LatticePoint): for tests.
  double Evaluate(const double* coefficients, const double* point) const;

private:
  struct FactorData
  {
    SimplexFactor Shape;
    int Count = 0;                                  ///< coefficients of this factor
    std::vector<std::vector<int>> Indices;          ///< multi-index (a_1..a_d) per coefficient
    std::vector<double> FromSamples;                ///< Count x Count, row-major
    std::vector<std::vector<double>> Childs;        ///< per child, Count x Count, row-major
    std::vector<std::vector<double>> ChildVertices; ///< per child, (d + 1) x d Cartesian
    int NumberOfChildren = 1;
  };
  static FactorData MakeFactor(const SimplexFactor& shape);
  // y = M x along axis f of the tensor (x, y: Count_ doubles).
  void ApplyAlongFactor(int f, const std::vector<double>& M, const double* x, double* y) const;

  std::vector<FactorData> Factors_;
  int Dimension_ = 0;
  int Count_ = 1;
  std::vector<int> Strides_;
  std::vector<double> Points_;
  std::vector<unsigned char> IsVertex_;
  std::vector<int> Vertices_;
  bool SamplesAreCoefficients_ = false;
  double Amplification_ = 1.0;
};

/// Bernstein basis function of multi-index (a_1..a_d) and degree n on the d-simplex at the
/// Cartesian point x (a_0 = n - sum a_i, lambda_0 = 1 - sum x_i).
double BernsteinSimplex(int dimension, int degree, const int* index, const double* x);

} // namespace hcs
