// Wilson score 95 % intervals against values worked by hand (z = 1.96):
//   centre = (p + z^2/2n) / (1 + z^2/n), half = z / (1 + z^2/n) * sqrt(p(1-p)/n + z^2/4n^2)
//   n = 20: z^2/n = 0.19208, 1 + z^2/n = 1.19208, z^2/2n = 0.09604, z^2/4n^2 = 0.0024010
//    0/20: centre 0.09604/1.19208 = 0.0806, half 1.6442 * sqrt(0.0024010) = 0.0806 -> [0, 0.1611]
//   10/20: centre 0.5, half 1.6442 * sqrt(0.0125 + 0.0024010) = 0.2007 -> [0.2993, 0.7007]
//   18/20: centre 0.99604/1.19208 = 0.8356, half 1.6442 * sqrt(0.0045 + 0.0024010) = 0.1366
//          -> [0.6990, 0.9721]
//   20/20: the mirror of 0/20 -> [0.8389, 1]
#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "core/eval/wilson.hpp"

using namespace seedumi;

namespace {
void expect_interval(int k, int n, double low, double high) {
  const RateInterval i = wilson_interval(k, n);
  EXPECT_NEAR(i.low, low, 5e-5) << k << "/" << n;
  EXPECT_NEAR(i.high, high, 5e-5) << k << "/" << n;
}
}  // namespace

TEST(EvalWilson, MatchesTheHandWorkedTable) {
  expect_interval(0, 20, 0.0, 0.1611);
  expect_interval(10, 20, 0.2993, 0.7007);
  expect_interval(18, 20, 0.6990, 0.9721);
  expect_interval(20, 20, 0.8389, 1.0);
}

TEST(EvalWilson, IsSymmetricAndNarrowsWithMoreTrials) {
  const RateInterval a = wilson_interval(3, 10);
  const RateInterval b = wilson_interval(7, 10);
  EXPECT_NEAR(a.low, 1.0 - b.high, 1e-12);
  EXPECT_NEAR(a.high, 1.0 - b.low, 1e-12);
  const RateInterval wide = wilson_interval(5, 10);
  const RateInterval narrow = wilson_interval(50, 100);
  EXPECT_LT(narrow.high - narrow.low, wide.high - wide.low);
}

TEST(EvalWilson, NoTrialsIsTheWholeRangeAndBadCountsAreRefused) {
  const RateInterval none = wilson_interval(0, 0);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_EQ(none.high, 1.0);
  EXPECT_THROW(wilson_interval(3, 2), ConfigError);
  EXPECT_THROW(wilson_interval(-1, 2), ConfigError);
}
