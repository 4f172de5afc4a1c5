// CostLimits: what a refused estimate says, and the default memory limit.
#include <unistd.h>

#include <gtest/gtest.h>

#include "graph_runtime/CostLimits.h"

using namespace skg;

TEST(CostLimits, WithinTheLimitsThereIsNoProblemAndBeyondTheMessageSaysByHowMuchAndWhatToChange) {
  const CostLimits limits{600.0, 2.0 * double(1ull << 30)};
  EXPECT_EQ(costProblem({599.0, 1.9 * double(1ull << 30), "X", "lower y"}, limits), "");
  EXPECT_EQ(costProblem({7300.0, 0.0, "Wei-Levoy synthesis (512 x 512)", "use search=tsvq"}, limits),
            "Wei-Levoy synthesis (512 x 512) would take about 2 h 2 min, over the limit of 10 min (--max-seconds); use search=tsvq");
  EXPECT_EQ(costProblem({1.0, 3.0 * double(1ull << 30), "CurveSpline at 16384 x 16384", "lower width and height"}, limits),
            "CurveSpline at 16384 x 16384 would need about 3.0 GiB, over the limit of 2.0 GiB (--max-memory-gb); lower width and height");
  const std::string both = costProblem({1e6, 1e12, "Z", ""}, limits);
  EXPECT_NE(both.find("--max-seconds"), std::string::npos);
  EXPECT_NE(both.find("and would need about"), std::string::npos);
  EXPECT_EQ(both.find(';'), std::string::npos) << "no advice given, none printed";
}

TEST(CostLimits, TheDefaultMemoryLimitIsThreeQuartersOfThePhysicalMemory) {
  const double physical = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
  EXPECT_NEAR(defaultMaxBytes(), std::max(0.75 * physical, double(1ull << 30)), 1.0);
  EXPECT_EQ(costProblem({0.0, 0.74 * physical, "A", ""}, CostLimits{}), "") << "0 in CostLimits means the default";
  EXPECT_NE(costProblem({0.0, 0.76 * physical, "A", ""}, CostLimits{}), "");
}

TEST(CostLimits, DurationsAndSizesReadAsAPersonWouldSayThem) {
  EXPECT_EQ(formatSeconds(45), "45 s");
  EXPECT_EQ(formatSeconds(600), "10 min");
  EXPECT_EQ(formatSeconds(3 * 3600 + 25 * 60), "3 h 25 min");
  EXPECT_EQ(formatSeconds(10 * 86400), "10 days");
  EXPECT_EQ(formatBytes(512 * 1024), "512 KiB");
  EXPECT_EQ(formatBytes(300.0 * (1 << 20)), "300 MiB");
  EXPECT_EQ(formatBytes(4.0 * double(1ull << 30)), "4.0 GiB");
  EXPECT_EQ(sizeText(4096, 2048), "4096 x 2048");
}
