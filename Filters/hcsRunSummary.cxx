#include "hcsRunSummary.h"

#include "hcsHierarchicalSmoother.h"

#include <iomanip>
#include <sstream>

namespace hcs
{
RunSummary SummarizeRun(const SmootherResult& result)
{
  RunSummary summary;
  summary.Ran = !result.History.empty();
  summary.Converged = result.Converged;
  summary.Aborted = result.Aborted;
  if (summary.Ran)
  {
    const SweepRecord& first = result.History.front();
    const SweepRecord& last = result.History.back();
    summary.Sweeps = last.Sweep;
    summary.InvertedBefore = first.InvertedCount;
    summary.InvertedAfter = last.InvertedCount;
    summary.Seconds = last.Seconds;
  }
  return summary;
}

namespace
{
std::string FileNameOf(const std::string& path)
{
  const std::size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string Plural(long long n, const char* what)
{
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}
} // namespace

std::string DescribeRun(const RunSummary& summary, bool failed)
{
  if (failed)
  {
    return "The last run failed: the Output Messages say why.";
  }
  if (!summary.Ran)
  {
    return "Not run yet.";
  }
  std::ostringstream text;
  text << std::fixed << std::setprecision(1);
  if (summary.Aborted)
  {
    text << "Aborted after " << Plural(summary.Sweeps, "sweep");
  }
  else if (summary.Converged)
  {
    text << "Converged after " << Plural(summary.Sweeps, "sweep");
  }
  else
  {
    text << "Not converged after " << Plural(summary.Sweeps, "sweep");
  }
  text << " in " << summary.Seconds << " s\n";
  if (summary.InvertedAfter > 0)
  {
    text << "Still tangled: " << Plural(summary.InvertedAfter, "inverted cell") << " ("
         << summary.InvertedBefore << " before)\n";
  }
  else if (summary.InvertedBefore > 0)
  {
    text << "Untangled: " << Plural(summary.InvertedBefore, "inverted cell")
         << " before, 0 after\n";
  }
  else
  {
    text << "No inverted cells, before or after\n";
  }
  text << "CAD: " << FileNameOf(summary.CADFileName)
       << (summary.CADFromUpstream ? " (from the input)" : "");
  return text.str();
}
} // namespace hcs
