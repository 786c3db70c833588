#include "hcsNodeStencil.h"

#include "hcsCellJacobianCache.h"
#include "hcsDeterminantPenalty.h"
#include "hcsDistortion.h"
#include "hcsReferenceElement.h"
#include "hcsRegularization.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

NodeStencil::NodeStencil(const LocalObjective& objective, long long node, const double x0[3])
  : Objective_(&objective)
  , Node_(node)
  , Dimension_(objective.ElementCoordinateDimension())
{
  objective.ToElementCoordinates(x0, Y0_);
  Exponent_ = objective.Exponent();
  if (Dimension_ == 2)
  {
    Build<2>(objective, Y0_);
  }
  else
  {
    Build<3>(objective, Y0_);
  }
}

template<int N>
void NodeStencil::Build(const LocalObjective& objective, const double* y0)
{
  const SmoothingMesh& mesh = objective.Mesh();
  const SmoothingTopology& topology = objective.Topology();
  const double* coordinates = objective.Coordinates();
  const auto n = static_cast<std::size_t>(Node_);
  const long long first = topology.NodeCellOffsets[n];
  const long long last = topology.NodeCellOffsets[n + 1];
  int count = 0;
  for (long long k = first; k < last; ++k)
  {
    const long long cell = topology.NodeCells[static_cast<std::size_t>(k)];
    const ReferenceElement& ref = objective.CellRule(cell);
    count += ref.NumberOfQuadraturePoints() + ref.NumberOfSamplePoints();
  }
  if (count > InlineTerms)
  {
    Overflow_.resize(static_cast<std::size_t>(count));
  }
  Term* terms = Overflow_.empty() ? Inline_.data() : Overflow_.data();
  Count_ = count;

  Term* term = terms;
  for (long long k = first; k < last; ++k)
  {
    const auto slot = static_cast<std::size_t>(k);
    const auto cell = static_cast<std::size_t>(topology.NodeCells[slot]);
    const int a = topology.NodeLocalIndex[slot];
    const ReferenceElement& ref = objective.CellRule(static_cast<long long>(cell));
    // Each cell keeps its own delta (the scale-free regularization: delta per cell).
    const CellView view{ mesh.CellConnectivity.data() + mesh.CellOffsets[cell],
      a,
      coordinates,
      y0,
      objective.CellDelta(static_cast<long long>(cell)) };
    if (objective.UsesStoredJacobians(static_cast<long long>(cell)))
    {
      term =
        AddStoredCellTerms<N>(*objective.JacobianCache(), static_cast<long long>(cell), view, term);
      continue;
    }
    // The linear cells with their node count known at compile time (unrolled loops).
    switch (ref.NumberOfNodes())
    {
      case 3:
        term = AddCellTerms<N, 3>(ref, view, term);
        break;
      case 4:
        term = AddCellTerms<N, 4>(ref, view, term);
        break;
      case 5:
        term = AddCellTerms<N, 5>(ref, view, term);
        break;
      case 6:
        term = AddCellTerms<N, 6>(ref, view, term);
        break;
      case 8:
        term = AddCellTerms<N, 8>(ref, view, term);
        break;
      default:
        term = AddCellTerms<N, 0>(ref, view, term);
        break;
    }
    // Lagrange cells (a 6-node triangle of order 2 too): their node samples.
    term = AddSampleTerms<N>(ref, view, term);
  }
  AddPenalties(objective, y0);
}

void NodeStencil::AddPenalties(const LocalObjective& objective, const double* y0)
{
  if (!objective.HasPenalties())
  {
    return; // no Lagrange cell lacks its proof (every linear mesh)
  }
  const SmoothingTopology& topology = objective.Topology();
  const auto n = static_cast<std::size_t>(Node_);
  std::vector<double> z;
  std::vector<double> dz;
  for (long long k = topology.NodeCellOffsets[n]; k < topology.NodeCellOffsets[n + 1]; ++k)
  {
    const auto slot = static_cast<std::size_t>(k);
    const long long cell = topology.NodeCells[slot];
    const double scale = objective.CellPenaltyScale(cell);
    if (!(scale > 0.0))
    {
      continue;
    }
    const auto c = static_cast<std::size_t>(cell);
    const int count = DeterminantPenaltyCoefficients(*topology.CellReference[c],
      objective.CertificateCache(),
      cell,
      objective.Mesh().CellConnectivity.data() + objective.Mesh().CellOffsets[c],
      topology.NodeLocalIndex[slot],
      y0,
      objective.Coordinates(),
      Dimension_,
      scale,
      z,
      &dz);
    PenaltyZ_.insert(PenaltyZ_.end(), z.begin(), z.begin() + count);
    PenaltyC_.insert(PenaltyC_.end(), dz.begin(), dz.begin() + count * Dimension_);
  }
}

double NodeStencil::Penalty(const double* d, double* g, double* H) const
{
  if (PenaltyZ_.empty())
  {
    return 0.0;
  }
  return DeterminantPenaltyAt(
    PenaltyZ_.data(), PenaltyC_.data(), static_cast<int>(PenaltyZ_.size()), Dimension_, d, g, H);
}

// A Lagrange cell from its stored S (hcsCellJacobianCache.h), quadrature points then node
// samples: S with node a moved to y0 is S_q - (x_a - y0) b_{q,a}^T, Q rank-one corrections
// instead of Q x nodes outer products (125 nodes per point for a hexahedron of order 4).
template<int N>
NodeStencil::Term* NodeStencil::AddStoredCellTerms(const CellJacobianCache& cache,
  long long cellId,
  const CellView& cell,
  Term* term) const
{
  const double* S = cache.CurrentJacobians(cellId, cell.Coordinates);
  const double* B = cache.NodeGradients(cellId, cell.A);
  const double* weights = cache.Weights(cellId);
  const long long node = cell.Nodes[cell.A];
  double u[N];
  for (int r = 0; r < N; ++r)
  {
    u[r] = cell.Coordinates[N * node + r] - cell.Y0[r];
  }
  for (int q = 0; q < cache.Points(cellId); ++q, ++term)
  {
    const double* b = B + N * q;
    double Sq[N * N];
    for (int r = 0; r < N; ++r)
    {
      for (int c = 0; c < N; ++c)
      {
        Sq[N * r + c] = S[N * N * q + N * r + c] - u[r] * b[c];
      }
    }
    SetTerm<N>(Sq, b, weights[q], cell.Delta, *term);
  }
  return term;
}

// The node samples of a Lagrange cell (ReferenceElement::SampleWeight): terms of the same form
// at the nodes, as in ElementObjective.
template<int N>
NodeStencil::Term* NodeStencil::AddSampleTerms(const ReferenceElement& ref,
  const CellView& cell,
  Term* term) const
{
  const long long* nodes = cell.Nodes;
  const int a = cell.A;
  const int count = ref.NumberOfNodes();
  for (int s = 0; s < ref.NumberOfSamplePoints(); ++s, ++term)
  {
    const double* B = ref.SampleIdealGradients(s);
    double S[N * N] = {};
    for (int i = 0; i < count; ++i)
    {
      for (int r = 0; r < N && i != a; ++r)
      {
        const double x = cell.Coordinates[N * nodes[i] + r] - cell.Y0[r];
        for (int c = 0; c < N; ++c)
        {
          S[N * r + c] += x * B[N * i + c];
        }
      }
    }
    SetTerm<N>(S, B + N * a, ref.SampleWeight(s), cell.Delta, *term);
  }
  return term;
}

// The terms of one cell (K nodes, or any number for K = 0). sum_i b_i = 0 (the shape functions
// sum to one), so S = sum_i (y_i - y_a) b_i^T: the same S from coordinates relative to the node,
// exact far from the origin too, with node a dropping out.
template<int N, int K>
NodeStencil::Term* NodeStencil::AddCellTerms(const ReferenceElement& ref,
  const CellView& cell,
  Term* term) const
{
  const long long* nodes = cell.Nodes;
  const int a = cell.A;
  const double* coordinates = cell.Coordinates;
  const double* y0 = cell.Y0;
  const int count = K > 0 ? K : ref.NumberOfNodes();
  constexpr int Gathered = K > 0 ? K : 1;
  double X[Gathered * N]; // relative coordinates, once per cell (K > 0)
  if constexpr (K > 0)
  {
    for (int i = 0; i < K; ++i)
    {
      for (int r = 0; r < N; ++r)
      {
        X[N * i + r] = coordinates[N * nodes[i] + r] - y0[r];
      }
    }
  }
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q, ++term)
  {
    const double* B = ref.IdealGradients(q);
    double S[N * N] = {}; // row-major
    for (int i = 0; i < count; ++i)
    {
      double x[N];
      for (int r = 0; r < N; ++r)
      {
        x[r] = K > 0 ? X[N * i + r] : coordinates[N * nodes[i] + r] - y0[r];
        x[r] = i == a ? 0.0 : x[r];
      }
      for (int r = 0; r < N; ++r)
      {
        for (int c = 0; c < N; ++c)
        {
          S[N * r + c] += x[r] * B[N * i + c];
        }
      }
    }
    SetTerm<N>(S, B + N * a, ref.Weight(q), cell.Delta, *term);
  }
  return term;
}

template<int N>
void NodeStencil::SetTerm(const double* S, const double* b, double weight, double delta, Term& term)
  const
{
  // cof(S): row i is the cross product of the other two rows (3D); the rotated rows in 2D.
  double C[N * N];
  if constexpr (N == 3)
  {
    for (int i = 0; i < 3; ++i)
    {
      const double* u = S + 3 * ((i + 1) % 3);
      const double* v = S + 3 * ((i + 2) % 3);
      C[3 * i + 0] = u[1] * v[2] - u[2] * v[1];
      C[3 * i + 1] = u[2] * v[0] - u[0] * v[2];
      C[3 * i + 2] = u[0] * v[1] - u[1] * v[0];
    }
  }
  else
  {
    C[0] = S[3];
    C[1] = -S[2];
    C[2] = -S[1];
    C[3] = S[0];
  }
  double sigma = 0.0;
  double F = 0.0;
  double bb = 0.0;
  for (int c = 0; c < N; ++c)
  {
    sigma += S[c] * C[c];
    bb += b[c] * b[c];
  }
  for (int i = 0; i < N * N; ++i)
  {
    F += S[i] * S[i];
  }
  for (int r = 0; r < 3; ++r)
  {
    double cb = 0.0;
    double sb = 0.0;
    for (int c = 0; r < N && c < N; ++c)
    {
      cb += C[N * r + c] * b[c];
      sb += S[N * r + c] * b[c];
    }
    term.C[r] = cb;
    term.S0b[r] = sb;
  }
  term.Sigma0 = sigma;
  term.F0 = F;
  term.BB = bb;
  term.Weight = weight;
  term.Delta = delta;
  term.FourDeltaSquared = 4.0 * delta * delta;
  // The warm start of Factor: h and h^(-1/3) at the centre.
  const double r = std::sqrt(sigma * sigma + term.FourDeltaSquared);
  const double h = sigma >= 0.0 ? 0.5 * (sigma + r) : 0.5 * term.FourDeltaSquared / (r - sigma);
  term.Root0 = N == 3 && h > 0.0 ? InverseCubeRoot(h) : 0.0;
  term.InvH0 = term.Root0 * term.Root0 * term.Root0;
}

namespace
{
// The general P = h(sigma)^(-2/N) with its sigma-derivatives (hcsDistortion.h), out of line: the
// hot loops take the fast path of NodeStencil::Factor.
template<int N>
[[gnu::noinline]] bool GeneralFactor(double sigma,
  double delta,
  bool derivatives,
  double& P,
  double& dP,
  double& d2P)
{
  return derivatives ? DistortionDeterminantFactor<N>(sigma, delta, P, dP, d2P)
                     : DistortionDeterminantPower<N>(sigma, delta, P);
}
} // namespace

// P = h(sigma)^(-2/N) and, if asked, dP/dsigma and d2P/dsigma2: DistortionDeterminantFactor to a
// few ulps, with a cheaper cube root in the common case of a valid cell near the stencil's
// centre (most evaluations of a run): h^(-1/3) is Root0 times a short series in eps = h / h0 - 1
// (error 0.15 eps^4 < 2e-9 for |eps| < 0.01) polished by one Newton step (error ~1e-17), a
// chain of 9 dependent operations instead of InverseCubeRoot's bit estimate and 4 Newton steps.
template<int N>
inline bool NodeStencil::Factor(const Term& term,
  double sigma,
  bool derivatives,
  double& P,
  double& dP,
  double& d2P) const
{
  if constexpr (N == 3)
  {
    if (sigma > 0.0)
    {
      const double r = std::sqrt(sigma * sigma + term.FourDeltaSquared);
      const double h = 0.5 * (sigma + r);
      const double eps = h * term.InvH0 - 1.0;
      if (eps < 0.01 && eps > -0.01)
      {
        double y =
          term.Root0 * (1.0 + eps * (-1.0 / 3.0 + eps * (2.0 / 9.0 + eps * (-14.0 / 81.0))));
        y *= (4.0 - h * y * y * y) * (1.0 / 3.0);
        P = y * y;
        if (derivatives)
        {
          constexpr double p = -2.0 / 3.0;
          const double invR = 1.0 / r;
          dP = p * P * invR;
          d2P = p * P * (p - sigma * invR) * invR * invR;
        }
        return true;
      }
    }
  }
  return GeneralFactor<N>(sigma, term.Delta, derivatives, P, dP, d2P);
}

template<int N, bool General>
double NodeStencil::ValueImpl(const double* d) const
{
  constexpr double InverseN = 1.0 / N; // a multiplication, not a division, per term
  double dd = 0.0;
  for (int i = 0; i < N; ++i)
  {
    dd += d[i] * d[i];
  }
  const Term* terms = Terms();
  double f = 0.0;
  for (int t = 0; t < Count_; ++t)
  {
    const Term& term = terms[t];
    double sigma = term.Sigma0;
    double F = term.F0 + term.BB * dd;
    for (int i = 0; i < N; ++i)
    {
      sigma += term.C[i] * d[i];
      F += 2.0 * term.S0b[i] * d[i];
    }
    double P, dP, d2P;
    if (!Factor<N>(term, sigma, false, P, dP, d2P))
    {
      return std::numeric_limits<double>::infinity();
    }
    const double e = std::max(F, 0.0) * P * InverseN - 1.0;
    if constexpr (General)
    {
      double first, second;
      f += term.Weight * DistortionPenalty(e, Exponent_, first, second);
    }
    else
    {
      f += 0.5 * term.Weight * e * e;
    }
  }
  return f;
}

template<int N, bool General>
double NodeStencil::DerivativesImpl(const double* d, double* g, double* H) const
{
  constexpr double InverseN = 1.0 / N;
  double dd = 0.0;
  for (int i = 0; i < N; ++i)
  {
    dd += d[i] * d[i];
  }
  const Term* terms = Terms();
  double f = 0.0;
  double gs[N] = {};
  double hs[N][N] = {};
  double diagonal = 0.0;
  for (int t = 0; t < Count_; ++t)
  {
    const Term& term = terms[t];
    double sigma = term.Sigma0;
    double F = term.F0 + term.BB * dd;
    double s[N];
    for (int i = 0; i < N; ++i)
    {
      sigma += term.C[i] * d[i];
      F += 2.0 * term.S0b[i] * d[i];
      s[i] = term.S0b[i] + term.BB * d[i];
    }
    F = std::max(F, 0.0);
    double P, dP, d2P;
    if (!Factor<N>(term, sigma, true, P, dP, d2P))
    {
      std::fill(g, g + N, 0.0);
      std::fill(H, H + N * N, 0.0);
      return std::numeric_limits<double>::infinity();
    }
    // The closed forms of hcsDistortion.h with s = S b and c = cof(S) b (constant in d),
    // accumulated as weighted outer products: H += w g g^T + alpha (s c^T + c s^T) +
    // gamma c c^T + beta I. With the penalty phi(e) of e = eta - 1 (e^2 / 2 for the paper's
    // objective), the g g^T weight is w phi''(e) and the others w phi'(e).
    const double* c = term.C;
    const double w = term.Weight;
    const double e = F * P * InverseN - 1.0;
    double first = e; // phi'(e)
    double outer = w; // w phi''(e)
    if constexpr (General)
    {
      double second;
      f += w * DistortionPenalty(e, Exponent_, first, second);
      outer = w * second;
    }
    const double a = 2.0 * P * InverseN;
    const double mixed = 2.0 * dP * InverseN;
    const double half = 0.5 * F * mixed;
    double gradEta[N];
    double wg[N];
    for (int i = 0; i < N; ++i)
    {
      gradEta[i] = a * s[i] + half * c[i];
      wg[i] = outer * gradEta[i];
    }
    const double we = w * first;
    const double alpha = we * mixed;
    const double gamma = we * F * d2P * InverseN;
    diagonal += we * a * term.BB;
    if constexpr (!General)
    {
      f += 0.5 * we * e;
    }
    double as[N];
    double gc[N];
    for (int i = 0; i < N; ++i)
    {
      if constexpr (General)
      {
        gs[i] += we * gradEta[i];
      }
      else
      {
        gs[i] += e * wg[i];
      }
      as[i] = alpha * s[i];
      gc[i] = gamma * c[i];
    }
    for (int i = 0; i < N; ++i)
    {
      for (int j = i; j < N; ++j)
      {
        hs[i][j] += wg[i] * gradEta[j] + as[i] * c[j] + c[i] * as[j] + gc[i] * c[j];
      }
    }
  }
  for (int i = 0; i < N; ++i)
  {
    hs[i][i] += diagonal;
  }
  for (int i = 0; i < N; ++i)
  {
    g[i] = gs[i];
    for (int j = 0; j < N; ++j)
    {
      H[N * i + j] = i <= j ? hs[i][j] : hs[j][i];
    }
  }
  return f;
}

double NodeStencil::Value(const double x[3]) const
{
  double y[3];
  Objective_->ToElementCoordinates(x, y);
  const double d[3] = { y[0] - Y0_[0], y[1] - Y0_[1], Dimension_ == 3 ? y[2] - Y0_[2] : 0.0 };
  double value;
  if (Exponent_ != 2.0)
  {
    value = Dimension_ == 2 ? ValueImpl<2, true>(d) : ValueImpl<3, true>(d);
  }
  else
  {
    value = Dimension_ == 2 ? ValueImpl<2, false>(d) : ValueImpl<3, false>(d);
  }
  return value + Penalty(d, nullptr, nullptr);
}

double NodeStencil::Derivatives(const double x[3], double gradient[3], double hessian[9]) const
{
  double y[3];
  Objective_->ToElementCoordinates(x, y);
  const double d[3] = { y[0] - Y0_[0], y[1] - Y0_[1], Dimension_ == 3 ? y[2] - Y0_[2] : 0.0 };
  double g[3];
  double H[9];
  double value;
  if (Exponent_ != 2.0)
  {
    value = Dimension_ == 2 ? DerivativesImpl<2, true>(d, g, H) : DerivativesImpl<3, true>(d, g, H);
  }
  else
  {
    value =
      Dimension_ == 2 ? DerivativesImpl<2, false>(d, g, H) : DerivativesImpl<3, false>(d, g, H);
  }
  value += Penalty(d, g, H);
  Objective_->LiftDerivatives(g, H, gradient, hessian);
  return value;
}

} // namespace hcs
