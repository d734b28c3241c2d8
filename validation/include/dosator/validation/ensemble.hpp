// Statistics of the ensemble consistency test (issue 15, "Bits"; the model: CESM's Ensemble Consistency Test,
// Baker et al., Geosci. Model Dev. 8, 2829-2840, 2015): are two ensembles of a chaotic run (the old and the
// new engine, each over the same perturbed starts) samples of one distribution? DEM is chaotic (a last-bit
// change anywhere gives another packing), so a change that alters the bits can only be judged this way.
//
// Two-sample permutation tests (Good, "Permutation, Parametric and Bootstrap Tests of Hypotheses", 3rd ed.,
// Ch. 3): exact over every split of the pooled sample when there are at most `exact_limit` splits, else over
// a fixed number of random splits from a fixed seed (the p-value is then reproducible, and its Monte-Carlo
// error is stated). No distributional assumption: under the null hypothesis the false-alarm rate is at most
// the level, for any sample size.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dosator::validation {

struct PermutationTest {
  double statistic = 0;   // observed value (difference of means, or of mean absolute deviations)
  double p_value = 1;     // two-sided: share of splits at least as extreme as the observed one
  std::size_t splits = 0; // splits evaluated
  bool exact = false;     // every split (else random ones)
};

constexpr std::size_t exact_limit = 200000;   // C(20, 10) = 184756: two ensembles of 10 are exact
constexpr std::size_t random_splits = 200000; // else: Monte-Carlo error of p <= 0.5 / sqrt(2e5) ~ 1e-3

// Difference of the means, mean(b) - mean(a).
PermutationTest mean_shift_test(const std::vector<double>& a, const std::vector<double>& b,
                                std::uint64_t seed = 1);
// Difference of the spreads (Brown-Forsythe: mean absolute deviation from each sample's own median), so a
// change that widens or narrows the scatter of the dosed mass is caught even with equal means.
PermutationTest spread_test(const std::vector<double>& a, const std::vector<double>& b,
                            std::uint64_t seed = 1);

// Bonferroni: a family of m tests at family-wise false-alarm rate alpha passes when every p >= alpha / m.
double bonferroni_level(double alpha, std::size_t tests);

} // namespace dosator::validation
