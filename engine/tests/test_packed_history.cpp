// The neighbour list's 32-byte history records (core/packed_history.hpp): the sliding flag in the sign bit of
// delta_max. Every value the laws write must come back bit for bit, since the stored references and the
// SIMD path's equality with the scalar one (test_simd_pair_loop.cpp compares the packed arrays) rest on it.
#include "dosator/core/packed_history.hpp"
#include "dosator/core/wall_history.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

namespace dosator {
namespace {

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

// delta_max as the laws leave it: 0 (fresh, or Hertz), the smallest and largest doubles, the overlaps of
// the thesis' particles (1e-9 .. 1e-5 m), and infinity (a blown-up run's state is still stored as it was).
const std::vector<double> delta_maxima{
    0.0,     std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),     1e-9, 3.7e-6,
    1.25e-5, std::numeric_limits<double>::max(),        std::numeric_limits<double>::infinity()};
// Springs with signed zeros, a NaN and mixed signs: pack stores the spring as it is.
const std::vector<Vec3> springs{{0.0, 0.0, 0.0},
                                {-0.0, 0.0, -0.0},
                                {1e-9, -2e-9, 3e-12},
                                {std::numeric_limits<double>::quiet_NaN(), -1.0, 0.5}};

TEST(PackedHistory, IsFourDoublesAndZeroIsAFreshContact) {
  EXPECT_EQ(sizeof(PackedHistory), 4 * sizeof(double));
  const PackedHistory zero = pack(ContactHistory{});
  EXPECT_EQ(bits(zero.delta_max_sliding), 0u);
  EXPECT_FALSE(holds_history(PackedHistory{}));
  const ContactHistory fresh = unpack(PackedHistory{});
  EXPECT_EQ(bits(fresh.delta_max), 0u);
  EXPECT_EQ(fresh.sliding, 0);
}

TEST(PackedHistory, RoundTripIsExactForEveryValueTheLawsWrite) {
  int cases = 0;
  for (const Vec3& s : springs)
    for (double dm : delta_maxima)
      for (std::uint8_t sliding : {std::uint8_t{0}, std::uint8_t{1}}) {
        ContactHistory h;
        h.spring = s;
        h.delta_max = dm;
        h.sliding = sliding;
        const PackedHistory p = pack(h);
        const ContactHistory back = unpack(p);
        EXPECT_EQ(bits(back.spring.x), bits(s.x));
        EXPECT_EQ(bits(back.spring.y), bits(s.y));
        EXPECT_EQ(bits(back.spring.z), bits(s.z));
        EXPECT_EQ(bits(back.delta_max), bits(dm)) << "delta_max " << dm << ", sliding " << int(sliding);
        EXPECT_EQ(back.sliding, sliding) << "delta_max " << dm;
        // The flag is the sign bit and nothing else: the magnitude's bits are delta_max's.
        EXPECT_EQ(bits(p.delta_max_sliding), bits(dm) | (std::uint64_t{sliding} << 63));
        EXPECT_EQ(holds_history(p), holds_history(h)) << "delta_max " << dm << ", sliding " << int(sliding);
        ++cases;
      }
  EXPECT_EQ(cases, 64);
}

// A contact that slides with no delta_max (Hertz: delta_max stays 0) is stored as -0.0: held, and read back
// as sliding; a plain comparison with 0.0 would not see it.
TEST(PackedHistory, SlidingWithoutDeltaMaxIsHeld) {
  ContactHistory h;
  h.sliding = 1;
  const PackedHistory p = pack(h);
  EXPECT_TRUE(p.delta_max_sliding == 0.0);
  EXPECT_TRUE(holds_history(p));
  EXPECT_EQ(unpack(p).sliding, 1);
  EXPECT_EQ(bits(unpack(p).delta_max), 0u);
}

} // namespace
} // namespace dosator
