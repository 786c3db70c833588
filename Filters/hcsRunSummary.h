// The outcome of one smoothing run in the few numbers a user looks at first, and as the text
// ParaView shows on the filter's panel.
#pragma once

#include <string>

namespace hcs
{
struct SmootherResult;

struct RunSummary
{
  bool Ran = false;       ///< a run finished (possibly aborted or not converged)
  bool Converged = false; ///< the displacement fell below the tolerance
  bool Aborted = false;
  int Sweeps = 0;
  long long InvertedBefore = 0; ///< inverted smoothed cells in the input
  long long InvertedAfter = 0;  ///< ... and in the output
  double Seconds = 0.0;         ///< wall time of the sweeps
  std::string CADFileName;      ///< the model used
  bool CADFromUpstream = false; ///< taken from the input's field data (the reader's file)

  bool Untangled() const { return this->Ran && this->InvertedAfter == 0; }
};

/// The summary of a finished run (the history's first and last rows).
RunSummary SummarizeRun(const SmootherResult& result);

/// A few short lines for the panel, e.g. "Converged after 12 sweeps in 9.8 s" /
/// "Untangled: 13856 inverted cells before, 0 after" / "CAD: gear_half.step (from the input)".
/// Before any run, or after a failed one, a line saying so.
std::string DescribeRun(const RunSummary& summary, bool failed);
} // namespace hcs
