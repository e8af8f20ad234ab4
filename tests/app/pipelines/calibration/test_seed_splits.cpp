// The grasp seeds of a run's train / validation / test splits never overlap, within a run or
// across runs of other seeds (what a study relies on: every run gets its own seed).
#include <gtest/gtest.h>

#include <vector>

#include "core/calibration/calibration_types.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

std::vector<SeedRange> ranges(const SeedSplits& s) {
  return {s.train, s.validation, s.test};
}

TEST(SeedSplits, SplitsOfOneRunAreDisjoint) {
  for (const CalibrationScale scale :
       {CalibrationScale::Tiny, CalibrationScale::Quick, CalibrationScale::Paper}) {
    const SeedSplits s = seed_splits(calibration_options(scale), 5);
    EXPECT_FALSE(s.train.overlaps(s.validation)) << scale_name(scale);
    EXPECT_FALSE(s.train.overlaps(s.test)) << scale_name(scale);
    EXPECT_FALSE(s.validation.overlaps(s.test)) << scale_name(scale);
    EXPECT_GT(s.test.count, 0U);
  }
}

TEST(SeedSplits, RunsOfOtherSeedsShareNoGrasp) {
  CalibrationOptions a = calibration_options(CalibrationScale::Paper);  // the largest splits
  CalibrationOptions b = a;
  for (std::uint64_t seed_a = 1; seed_a <= 6; ++seed_a)
    for (std::uint64_t seed_b = seed_a + 1; seed_b <= 7; ++seed_b) {
      a.seed = seed_a;
      b.seed = seed_b;
      for (const SeedRange& ra : ranges(seed_splits(a, 5)))
        for (const SeedRange& rb : ranges(seed_splits(b, 5)))
          EXPECT_FALSE(ra.overlaps(rb)) << seed_a << " vs " << seed_b;
    }
}

TEST(SeedSplits, OverlapIsDetected) {
  EXPECT_TRUE((SeedRange{10, 5}).overlaps({14, 1}));
  EXPECT_FALSE((SeedRange{10, 5}).overlaps({15, 1}));
  EXPECT_FALSE((SeedRange{10, 0}).overlaps({10, 3}));
}

TEST(SeedSplits, SplitLargerThanItsSpanIsRefused) {
  CalibrationOptions o = calibration_options(CalibrationScale::Tiny);
  o.train_grasps_per_object = kSplitSeedSpan / 5 + 1;
  EXPECT_THROW(seed_splits(o, 5), ConfigError);
  o = calibration_options(CalibrationScale::Tiny);
  o.seed = ~std::uint64_t{0};
  EXPECT_THROW(seed_splits(o, 5), ConfigError);
}

TEST(ExoUnits, EachRunSeedWearsOtherUnits) {
  CalibrationOptions o = calibration_options(CalibrationScale::Tiny);
  o.seed = 1;
  const ExoUnitSeeds one = exo_unit_seeds(o);
  EXPECT_EQ(one.human, 1U);  // seed 1 wears the rig's default units
  EXPECT_EQ(one.robot, 2U);
  o.seed = 2;
  const ExoUnitSeeds two = exo_unit_seeds(o);
  EXPECT_NE(two.human, one.human);
  EXPECT_NE(two.robot, one.robot);
  EXPECT_NE(two.human, two.robot);
  o.human_exo_seed = 77;
  EXPECT_EQ(exo_unit_seeds(o).human, 77U);
}

}  // namespace
}  // namespace seedumi
