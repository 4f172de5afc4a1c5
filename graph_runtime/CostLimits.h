#pragma once
// Limits on one node's computation, and the estimates that enforce them.
//
// A parameter can ask for hours of work or more memory than the machine has
// (Wei-Levoy's exhaustive search at 512 x 512, a 16384 x 16384 map): the cook
// must refuse that at once with the estimate, the limit and what to change,
// not run until a farm's wall-clock kill or the kernel's OOM killer. Kernels
// whose cost grows with their parameters compute a CostEstimate before they
// allocate or loop, and ComputeContext::checkCost() compares it with the
// cook's CostLimits (skingraph-cook: --max-seconds, --max-memory-gb).
//
// Estimates are of the work the kernel itself will do, from the sizes it
// knows (its parameters and its inputs' dimensions), calibrated on this
// project's benchmark machine (2 cores); they aim to be right within a factor
// of two, which is what a limit needs. Everything an estimate does not cover
// still honours cancellation (ComputeContext::progress).

#include <stdexcept>
#include <string>

namespace skg {

struct CostLimits {
  double maxSeconds = 3600.0;  // one node's computation
  double maxBytes = 0.0;       // one node's working memory; 0: defaultMaxBytes()
};

// Three quarters of the physical memory (sysconf), at least 1 GiB.
double defaultMaxBytes();

struct CostEstimate {
  double seconds = 0.0;
  double bytes = 0.0;
  std::string what;   // the computation, with its sizes: "Wei-Levoy exhaustive search, 512 x 512 from 128 x 128"
  std::string lower;  // what lowers it: "lower width and height, or use search=tsvq"
};

// "4096 x 2048": for the `what` of estimates.
std::string sizeText(double width, double height);

// Empty when the estimate is within the limits, else the message saying by
// how much it is over, which option raises the limit and what lowers the cost.
std::string costProblem(const CostEstimate& estimate, const CostLimits& limits);

// Thrown by ComputeContext::checkCost(); the node fails with its message.
class ResourceLimitError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// "2 h 10 min", "45 s", "3.2 GiB": for messages.
std::string formatSeconds(double seconds);
std::string formatBytes(double bytes);

}  // namespace skg
