// Pass (1) of the SIMD pair loop, the compaction (pair_kernels.hpp), on hand-made lists: the scalar
// compactor keeps exactly the entries this test's own reading of the touching test keeps (minimum image,
// !(d^2 >= (R_i + R_j)^2) with NaN kept, a cohesion range), and every path's own compactor gives the scalar
// one's arrays bit for bit: each kept entry's particles, entry number and separation, the separated entries,
// the running count per row and the touching count. The rows are of every length from 0 to 19 (a vector of 8
// entries holds none, part of one, one or several rows), the separations cross the periodic boundaries both
// ways, and some pairs touch exactly (not kept).
#include "dosator/core/box.hpp"
#include "dosator/core/pair_kernels.hpp"
#include "dosator/process/packing.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

using namespace dosator;

namespace {

struct HandList {
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<std::uint16_t> material;
  std::vector<std::uint32_t> row_start{0}, partner;
  std::vector<PackedHistory> history;
  std::vector<Vec3> velocity, angular_velocity, force, torque; // prefetched only (PairPrefetch)
  std::vector<double> mass;
  Vec3 half, full;
};

// 240 particles in a 0.4 mm box periodic in x and y (open in z), some up to 0.04 mm outside it (drift
// within the skin), radii 40-90 um: about a fifth of random pairs touch. Row i lists (i * 7) % 20 random
// partners; particle 17 has a NaN coordinate; rows 5 and 6 list pairs that touch exactly (a distance of
// R_i + R_j that is exact in binary).
HandList hand_list() {
  HandList l;
  constexpr double side = 0.4e-3;
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {side, side, side};
  box.periodic = {true, true, false};
  l.half = box.half_length();
  l.full = box.full_length();
  Random rng(5);
  constexpr std::uint32_t n = 240;
  for (std::uint32_t i = 0; i < n; ++i) {
    l.position.push_back(
        {side * (1.2 * rng.uniform() - 0.1), side * (1.2 * rng.uniform() - 0.1), side * rng.uniform()});
    l.radius.push_back(40e-6 + 50e-6 * rng.uniform());
    l.material.push_back(0);
  }
  l.position[17].y = std::numeric_limits<double>::quiet_NaN();
  // Exact contacts: R = 2^-15 m each, centres 2^-14 m apart along x and along y (every coordinate, the
  // separation and its square exact in binary).
  const double r = std::ldexp(1.0, -15), a = std::ldexp(1.0, -13), b = std::ldexp(1.0, -12);
  for (std::uint32_t i : {5u, 6u, 200u, 201u})
    l.radius[i] = r;
  l.position[5] = {a, a, a};
  l.position[200] = {a + 2 * r, a, a};
  l.position[6] = {b, b, b};
  l.position[201] = {b, b - 2 * r, b};
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t count = (i * 7) % 20;
    if (i == 5) l.partner.push_back(200);
    if (i == 6) l.partner.push_back(201);
    for (std::uint32_t k = 0; k < count; ++k)
      l.partner.push_back(static_cast<std::uint32_t>(rng.uniform() * n) % n);
    l.row_start.push_back(static_cast<std::uint32_t>(l.partner.size()));
  }
  l.history.assign(l.partner.size(), PackedHistory{});
  for (auto* v : {&l.velocity, &l.angular_velocity, &l.force, &l.torque})
    v->assign(n, Vec3{});
  l.mass.assign(n, 1e-9);
  return l;
}

// later: with the later passes' arrays to prefetch (PairPrefetch), else none (the compactors then prefetch
// only what they read). Prefetches move no value, so both must give the same arrays.
PairCompactInput input(const HandList& l, double range, bool later) {
  return {l.position.data(),
          l.radius.data(),
          l.material.data(),
          1,
          l.partner.data(),
          l.row_start.data(),
          l.history.data(),
          static_cast<std::uint32_t>(l.partner.size() - 1),
          l.half,
          l.full,
          range,
          later ? PairPrefetch{l.velocity.data(), l.angular_velocity.data(), l.mass.data(), l.force.data(),
                               l.torque.data()}
                : PairPrefetch{}};
}

struct Compacted {
  PairCompaction result;
  PairScratch scratch;
};

Compacted run(PairCompactor compact, const HandList& l, double range, std::uint32_t begin, std::uint32_t end,
              bool later = true) {
  Compacted c;
  c.scratch.reserve(l.row_start[end] - l.row_start[begin]);
  c.scratch.row_end.resize(end - begin);
  c.result = compact(input(l, range, later), begin, end, c.scratch.compact_arrays());
  return c;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// The chunks compacted: the whole list, single rows (empty, one entry, 19 entries), and spans that begin
// and end inside what a vector of 8 entries covers.
const std::vector<std::pair<std::uint32_t, std::uint32_t>> chunks{
    {0, 240}, {0, 1}, {5, 6}, {6, 7}, {37, 38}, {3, 4}, {13, 61}, {100, 239}, {17, 18}};

} // namespace

TEST(PairCompaction, ScalarKeepsTheTouchingEntriesInListOrder) {
  const HandList l = hand_list();
  for (const double range : {0.0, 12e-6}) {
    const Compacted c = run(&compact_rows_scalar, l, range, 0, 240);
    std::vector<std::uint32_t> kept, gone;
    std::size_t touching = 0, exact = 0, nan = 0;
    for (std::uint32_t i = 0; i < 240; ++i) {
      for (std::uint32_t e = l.row_start[i]; e < l.row_start[i + 1]; ++e) {
        const std::uint32_t j = l.partner[e];
        const Vec3 d = minimum_image(l.position[i] - l.position[j], l.half, l.full);
        const double dist2 = dot(d, d), sum = l.radius[i] + l.radius[j];
        const bool is_nan = std::isnan(dist2);
        touching += is_nan || dist2 < sum * sum;
        exact += dist2 == sum * sum;
        nan += is_nan;
        (is_nan || dist2 < (sum + range) * (sum + range) ? kept : gone).push_back(e);
      }
      EXPECT_EQ(c.scratch.row_end[i], kept.size()) << "row " << i;
    }
    ASSERT_EQ(exact, 2u) << "the two exact contacts";
    ASSERT_GT(nan, 0u);
    ASSERT_GT(kept.size(), 100u);
    ASSERT_GT(gone.size(), 100u);
    ASSERT_EQ(c.result.kept, kept.size());
    ASSERT_EQ(c.result.apart, gone.size());
    EXPECT_EQ(c.result.touching, touching);
    for (std::size_t k = 0; k < kept.size(); ++k) {
      ASSERT_EQ(c.scratch.entry[k], kept[k]);
      const std::uint32_t e = kept[k], j = l.partner[e];
      EXPECT_EQ(c.scratch.second[k], j);
      EXPECT_EQ(l.row_start[c.scratch.first[k]] <= e && e < l.row_start[c.scratch.first[k] + 1], true);
      const Vec3 d = minimum_image(l.position[c.scratch.first[k]] - l.position[j], l.half, l.full);
      EXPECT_TRUE(same_bits(c.scratch.dx[k], d.x) && same_bits(c.scratch.dy[k], d.y) &&
                  same_bits(c.scratch.dz[k], d.z))
          << "entry " << e;
      EXPECT_EQ(c.scratch.ri[k], l.radius[c.scratch.first[k]]) << "entry " << e;
      EXPECT_EQ(c.scratch.rj[k], l.radius[j]) << "entry " << e;
      // The minimum image: no component beyond half the periodic sides (NaN aside).
      if (!std::isnan(d.y)) {
        EXPECT_LE(std::fabs(d.x), l.half.x);
      }
    }
    for (std::size_t a = 0; a < gone.size(); ++a)
      ASSERT_EQ(c.scratch.separated[a], gone[a]);
  }
}

TEST(PairCompaction, EveryPathsCompactorGivesTheScalarArrays) {
  const HandList l = hand_list();
  std::size_t compared = 0;
  for (const PairPath path : available_pair_paths()) {
    const PairKernels kernels = pair_kernels(path);
    if (path == PairPath::avx2 || path == PairPath::avx512) {
      EXPECT_NE(kernels.compact, nullptr) << kernels.description() << " has its own compactor";
    }
    if (kernels.compact == nullptr) continue;
    for (const double range : {0.0, 12e-6})
      for (const auto& [begin, end] : chunks) {
        // Every other chunk without the later passes' prefetches, on the scalar side and the path's.
        const bool later = (begin + end) % 2 == 0;
        const std::string what = kernels.description() + ", rows " + std::to_string(begin) + " .. " +
                                 std::to_string(end) + ", range " + std::to_string(range) +
                                 (later ? "" : ", no later prefetches");
        const Compacted a = run(&compact_rows_scalar, l, range, begin, end, later);
        const Compacted b = run(kernels.compact, l, range, begin, end, later);
        ASSERT_EQ(a.result.kept, b.result.kept) << what;
        ASSERT_EQ(a.result.apart, b.result.apart) << what;
        EXPECT_EQ(a.result.touching, b.result.touching) << what;
        for (std::uint32_t r = 0; r < end - begin; ++r)
          ASSERT_EQ(a.scratch.row_end[r], b.scratch.row_end[r]) << what << ", row " << begin + r;
        for (std::uint32_t k = 0; k < a.result.kept; ++k) {
          ASSERT_EQ(a.scratch.first[k], b.scratch.first[k]) << what << ", contact " << k;
          ASSERT_EQ(a.scratch.second[k], b.scratch.second[k]) << what << ", contact " << k;
          ASSERT_EQ(a.scratch.entry[k], b.scratch.entry[k]) << what << ", contact " << k;
          ASSERT_TRUE(same_bits(a.scratch.dx[k], b.scratch.dx[k]) &&
                      same_bits(a.scratch.dy[k], b.scratch.dy[k]) &&
                      same_bits(a.scratch.dz[k], b.scratch.dz[k]))
              << what << ", contact " << k;
          ASSERT_TRUE(same_bits(a.scratch.ri[k], b.scratch.ri[k]) &&
                      same_bits(a.scratch.rj[k], b.scratch.rj[k]))
              << what << ", contact " << k;
        }
        for (std::uint32_t s = 0; s < a.result.apart; ++s)
          ASSERT_EQ(a.scratch.separated[s], b.scratch.separated[s]) << what << ", separated " << s;
        ++compared;
      }
  }
  if (compared == 0) GTEST_SKIP() << "no path of this CPU and build has a compactor of its own";
}
