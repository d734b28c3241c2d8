// Two-sample permutation tests of the ensemble consistency test (ensemble.hpp).
#include "dosator/validation/ensemble.hpp"

#include "dosator/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace dosator::validation {

namespace {

// C(n, k), saturating at limit + 1 (only compared with the limit).
std::size_t binomial(std::size_t n, std::size_t k, std::size_t limit) {
  double c = 1;
  for (std::size_t i = 1; i <= k; ++i) {
    c = c * static_cast<double>(n - k + i) / static_cast<double>(i);
    if (c > static_cast<double>(limit)) return limit + 1;
  }
  return static_cast<std::size_t>(std::llround(c));
}

// Visits every k-subset of {0..n-1} (the members put into the second ensemble), lexicographically.
template <class Visit>
void for_each_split(std::size_t n, std::size_t k, Visit&& visit) {
  std::vector<std::size_t> idx(k);
  std::iota(idx.begin(), idx.end(), 0);
  while (true) {
    visit(idx);
    std::size_t i = k;
    while (i > 0 && idx[i - 1] == n - k + i - 1)
      --i;
    if (i == 0) return;
    ++idx[i - 1];
    for (std::size_t j = i; j < k; ++j)
      idx[j] = idx[j - 1] + 1;
  }
}

// The permutation test of the difference of the means, mean(b) - mean(a), over the splits of a and b pooled.
// A split's statistic from the sum of its second part alone: s_b / k - (total - s_b) / (n - k).
PermutationTest permutation_test(const std::vector<double>& a, const std::vector<double>& b,
                                 std::uint64_t seed) {
  if (a.size() < 2 || b.size() < 2) throw InputError("ensemble test: each ensemble needs at least 2 members");
  std::vector<double> pooled(a);
  pooled.insert(pooled.end(), b.begin(), b.end());
  const std::size_t n = pooled.size(), k = b.size();
  const double total = std::accumulate(pooled.begin(), pooled.end(), 0.0);
  const auto difference = [&](double sum_b) {
    return sum_b / static_cast<double>(k) - (total - sum_b) / static_cast<double>(n - k);
  };
  PermutationTest t;
  t.statistic = difference(std::accumulate(b.begin(), b.end(), 0.0));
  // A split counts as extreme if |s| >= |observed| up to rounding: the same split summed in another order
  // can differ in the last bits, and must not be lost.
  const double threshold = std::fabs(t.statistic) * (1 - 1e-12);
  std::size_t extreme = 0;
  const auto visit = [&](const std::vector<std::size_t>& idx) {
    double sum_b = 0;
    for (std::size_t i : idx)
      sum_b += pooled[i];
    extreme += std::fabs(difference(sum_b)) >= threshold ? 1 : 0;
    ++t.splits;
  };
  if (binomial(n, k, exact_limit) <= exact_limit) {
    t.exact = true;
    for_each_split(n, k, visit);
  } else {
    std::mt19937_64 rng(seed);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::vector<std::size_t> observed(order.begin() + static_cast<std::ptrdiff_t>(a.size()), order.end());
    visit(observed); // the observed split is one of the splits (Phipson & Smyth 2010: p is never 0)
    for (std::size_t r = 1; r < random_splits; ++r) {
      std::shuffle(order.begin(), order.end(), rng);
      visit(std::vector<std::size_t>(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k)));
    }
  }
  t.p_value = static_cast<double>(extreme) / static_cast<double>(t.splits);
  return t;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Absolute deviations from each sample's own median (Brown & Forsythe 1974).
std::vector<double> deviations(const std::vector<double>& x) {
  const double m = median(x);
  std::vector<double> d;
  d.reserve(x.size());
  for (double v : x)
    d.push_back(std::fabs(v - m));
  return d;
}

} // namespace

PermutationTest mean_shift_test(const std::vector<double>& a, const std::vector<double>& b,
                                std::uint64_t seed) {
  return permutation_test(a, b, seed);
}

PermutationTest spread_test(const std::vector<double>& a, const std::vector<double>& b, std::uint64_t seed) {
  // The deviations are taken within each original sample, then permuted (the Brown-Forsythe test as a
  // permutation test of the mean deviation).
  return mean_shift_test(deviations(a), deviations(b), seed);
}

double bonferroni_level(double alpha, std::size_t tests) {
  if (!(alpha > 0 && alpha < 1)) throw InputError("ensemble test: the false-alarm rate must be in (0, 1)");
  return alpha / static_cast<double>(std::max<std::size_t>(1, tests));
}

} // namespace dosator::validation
