// The regularised determinant h(sigma) of the untangling-and-smoothing distortion, and the
// automatic choice of its parameter delta.
//
// h(sigma) = (sigma + sqrt(sigma^2 + 4 delta^2)) / 2 is positive for every sigma when delta > 0,
// tends to sigma for sigma >> delta and to delta^2 / |sigma| for sigma << -delta, so the
// regularised distortion stays finite and smooth through sigma = 0 and the optimiser can pull
// an inverted element back. For sigma < 0 the formula cancels catastrophically; the
// equivalent h = 2 delta^2 / (sqrt(sigma^2 + 4 delta^2) - sigma) is used instead.
//
// Units: sigma = det S where S = D(phi_P) D(phi_I)^-1 and the ideal element has unit measure,
// so sigma is (physical measure)/(unit ideal measure): length^n. delta has the same units.
#pragma once

namespace hcs
{

/// h(sigma) for delta >= 0. With delta = 0 it returns max(sigma, 0).
double RegularizedDeterminant(double sigma, double delta);

/// h, h' = dh/dsigma and h'' = d2h/dsigma2. Uses h' = h / r and h'' = 2 delta^2 / r^3 with
/// r = sqrt(sigma^2 + 4 delta^2); with delta = 0 and sigma > 0: h = sigma, h' = 1, h'' = 0.
/// Also returns r (needed by the distortion derivatives). Any output pointer may be null.
double RegularizedDeterminantDerivatives(double sigma,
  double delta,
  double* dh,
  double* d2h,
  double* r = nullptr);

/// Options of the automatic delta (all relative to the reference determinant, hence scale-free).
struct AutomaticDeltaOptions
{
  /// epsilon of the rule below, relative to the reference determinant.
  double Epsilon = 1e-3;
  /// Smallest relative delta returned: keeps h smooth and positive (a barrier rather than an
  /// infinite wall) on a valid mesh while changing the distortion of a valid element with
  /// relative determinant m by a relative amount of about (MinimumDelta / m)^2, i.e.
  /// nothing measurable (1e-12 for m = 1e-3).
  double MinimumDelta = 1e-9;
};

/// Automatic delta (Escobar et al.'s rule, made scale-free):
///   m = minimumDeterminant / referenceDeterminant   (the mesh's relative minimum det S)
///   delta_rel^2 = Epsilon * (Epsilon - m)   if m < Epsilon,   else 0,
///   delta = referenceDeterminant * max(delta_rel, MinimumDelta).
/// minimumDeterminant: the minimum of ElementMinimumDeterminant() over the elements to smooth;
/// referenceDeterminant: a typical |det S| of the mesh, e.g. the mean of |ElementMeasure()|
/// (> 0; for a mesh already scaled to unit element measure pass 1). Both in units of det S.
/// For a valid mesh (m >= Epsilon) delta is MinimumDelta * referenceDeterminant; for a
/// tangled mesh delta grows like sqrt(Epsilon |m|) so that h(m) is not negligible.
double AutomaticDelta(double minimumDeterminant,
  double referenceDeterminant = 1.0,
  const AutomaticDeltaOptions& options = AutomaticDeltaOptions());

/// The relative delta of the scale-free regularization (the smoother's default): every cell c
/// is regularised with delta_c = delta_rel * tau_c, tau_c its own reference measure (the measure
/// of the ideal-shaped cell with its mean edge length), so a graded mesh is treated like a
/// uniform one. m = min_c (min det S_c / tau_c) over the cells, tangled = some cell is not proved
/// valid:
///   tangled:   delta_rel = max(sqrt(Epsilon * max(Epsilon - m, 0)), MinimumDelta)
///   otherwise: delta_rel = MinimumDelta
/// A valid mesh gets the floor whatever its worst cell (a sliver of relative determinant 1e-6 is
/// valid and keeps its barrier); a tangled one Escobar's rule, relative to each cell's size.
double AutomaticRelativeDelta(double minimumRelativeDeterminant,
  bool tangled,
  const AutomaticDeltaOptions& options = AutomaticDeltaOptions());

} // namespace hcs
