#include "CostLimits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace skg {

double defaultMaxBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
  const double physical = pages > 0 && pageSize > 0 ? double(pages) * double(pageSize) : 0.0;
  return std::max(0.75 * physical, double(1ull << 30));
}

std::string formatSeconds(double s) {
  char buf[64];
  if (s < 100) std::snprintf(buf, sizeof buf, "%.0f s", std::max(0.0, s));
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else if (s < 86400 * 3) std::snprintf(buf, sizeof buf, "%.0f h %.0f min", std::floor(s / 3600), std::fmod(s, 3600) / 60);
  else std::snprintf(buf, sizeof buf, "%.3g days", s / 86400);
  return buf;
}

std::string formatBytes(double b) {
  char buf[64];
  if (b < double(1 << 20)) std::snprintf(buf, sizeof buf, "%.0f KiB", b / 1024);
  else if (b < double(1ull << 30)) std::snprintf(buf, sizeof buf, "%.0f MiB", b / double(1 << 20));
  else std::snprintf(buf, sizeof buf, "%.1f GiB", b / double(1ull << 30));
  return buf;
}

std::string sizeText(double width, double height) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f x %.0f", width, height);
  return buf;
}

std::string costProblem(const CostEstimate& e, const CostLimits& limits) {
  const double maxBytes = limits.maxBytes > 0 ? limits.maxBytes : defaultMaxBytes();
  std::string problems;
  if (e.seconds > limits.maxSeconds)
    problems = "would take about " + formatSeconds(e.seconds) + ", over the limit of " + formatSeconds(limits.maxSeconds) +
               " (--max-seconds)";
  if (e.bytes > maxBytes)
    problems += (problems.empty() ? "would need about " : " and would need about ") + formatBytes(e.bytes) +
                ", over the limit of " + formatBytes(maxBytes) + " (--max-memory-gb)";
  if (problems.empty()) return {};
  return e.what + " " + problems + (e.lower.empty() ? "" : "; " + e.lower);
}

}  // namespace skg
