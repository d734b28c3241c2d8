// The permutation tests of the ensemble consistency test: an exact p-value by hand, the false-alarm rate
// under the null hypothesis (at most the level, by construction of a permutation test), and the power against
// a shift of the mean and a change of the spread.
#include "dosator/validation/ensemble.hpp"

#include "dosator/error.hpp"

#include <gtest/gtest.h>

#include <random>

namespace dosator::validation {
namespace {

std::vector<double> normal_sample(std::mt19937_64& rng, std::size_t n, double mean, double sd) {
  std::normal_distribution<double> d(mean, sd);
  std::vector<double> v(n);
  for (double& x : v)
    x = d(rng);
  return v;
}

TEST(PermutationTest, ExactPValueByHand) {
  // {1,2,3} against {4,5,6}: of the C(6,3) = 20 splits only the observed one and its mirror image reach
  // |mean difference| = 3, so p = 2/20.
  const PermutationTest t = mean_shift_test({1, 2, 3}, {4, 5, 6});
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.splits, 20u);
  EXPECT_DOUBLE_EQ(t.statistic, 3.0);
  EXPECT_DOUBLE_EQ(t.p_value, 0.1);
  // Identical ensembles (an engine that keeps the bits): statistic 0, every split as extreme, p = 1.
  EXPECT_DOUBLE_EQ(mean_shift_test({5.1, 5.3, 5.2}, {5.1, 5.3, 5.2}).p_value, 1.0);
  EXPECT_THROW(mean_shift_test({1.0}, {2.0, 3.0}), InputError);
}

TEST(PermutationTest, FalseAlarmRateIsAtMostTheLevel) {
  // 400 pairs of ensembles of 8 from one distribution at level 0.05: the rejections are at most
  // Binomial(400, 0.05): mean 20, sd 4.4; 33 is the mean + 3 sd.
  std::mt19937_64 rng(2026);
  int rejected_mean = 0, rejected_spread = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto a = normal_sample(rng, 8, 5.7, 0.2), b = normal_sample(rng, 8, 5.7, 0.2);
    rejected_mean += mean_shift_test(a, b).p_value < 0.05 ? 1 : 0;
    rejected_spread += spread_test(a, b).p_value < 0.05 ? 1 : 0;
  }
  EXPECT_LE(rejected_mean, 33);
  EXPECT_LE(rejected_spread, 33);
}

TEST(PermutationTest, DetectsAShiftOfTheMeanAndOfTheSpread) {
  // Ensembles of 10: a shift of 1.5 sd is found at level 0.05 with power ~0.9 (two-sample t-test power,
  // which the permutation test approaches); a 3x wider spread with power ~0.7 (Brown-Forsythe). Over 100
  // trials each, the lower bounds are those powers minus 3 binomial sd.
  std::mt19937_64 rng(18);
  int found_shift = 0, found_spread = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const auto a = normal_sample(rng, 10, 0.0, 1.0);
    found_shift += mean_shift_test(a, normal_sample(rng, 10, 1.5, 1.0)).p_value < 0.05 ? 1 : 0;
    found_spread += spread_test(a, normal_sample(rng, 10, 0.0, 3.0)).p_value < 0.05 ? 1 : 0;
  }
  EXPECT_GE(found_shift, 81);
  EXPECT_GE(found_spread, 56);
}

TEST(PermutationTest, LargeEnsemblesUseReproducibleRandomSplits) {
  std::mt19937_64 rng(7);
  const auto a = normal_sample(rng, 12, 0.0, 1.0), b = normal_sample(rng, 12, 3.0, 1.0); // C(24,12) > limit
  const PermutationTest t = mean_shift_test(a, b, 42);
  EXPECT_FALSE(t.exact);
  EXPECT_EQ(t.splits, random_splits);
  EXPECT_LT(t.p_value, 1e-3);
  EXPECT_GE(t.p_value, 1.0 / static_cast<double>(random_splits)); // the observed split counts
  EXPECT_EQ(mean_shift_test(a, b, 42).p_value, t.p_value);        // same seed, same p
}

TEST(PermutationTest, BonferroniSplitsTheLevel) {
  EXPECT_DOUBLE_EQ(bonferroni_level(0.01, 48), 0.01 / 48);
  EXPECT_THROW(bonferroni_level(0.0, 4), InputError);
}

} // namespace
} // namespace dosator::validation
