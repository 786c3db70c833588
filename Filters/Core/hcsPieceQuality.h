// The quality statistics (Table 1 rows) and the 2D measuring frame of a mesh held in pieces:
// each piece passes its own cells, and every piece gets the whole mesh's figures.
//
// Why exact sums here too: the statistics of a distributed run must be the serial run's, not
// approximately but exactly, so that a user comparing the two tables sees the same digits; the
// means and deviations use hcsExactSum.h, minima and maxima are order-free anyway. A serial
// run (null piece) computes the same numbers the same way.
#pragma once

#include "hcsMeshPiece.h"
#include "hcsMeshQuality.h"

namespace hcs
{

/// Like ComputeQualityStatistics over the cells of every piece together (collective). The
/// standard deviation is two-pass about the global mean.
QualityStatistics PieceQualityStatistics(const double* quality,
  const double* scaledJacobian,
  const unsigned char* inverted,
  long long count,
  const PieceCollectives& collectives);

/// Like ComputeMeshPlanarFrame over the 2D cells of every piece; `use[c]` (null: all) says
/// which cells of this piece count (its own, not the ghost copies). Collective.
bool PiecePlanarFrame(const MeshView& mesh,
  const unsigned char* use,
  const PieceCollectives& collectives,
  PlanarFrame& frame);

/// MaximumPlaneDistance over the 2D cells of every piece (collective).
double PieceMaximumPlaneDistance(const MeshView& mesh,
  const PlanarFrame& frame,
  const PieceCollectives& collectives);

} // namespace hcs
