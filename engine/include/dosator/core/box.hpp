// Simulation box: each axis periodic or not. Non-periodic axes are bounded by walls (or open).
#pragma once
#include "dosator/core/vec3.hpp"

#include <array>
#include <limits>

namespace dosator {

struct Box {
  Vec3 lo, hi;                                  // [m]; only periodic axes need finite bounds
  std::array<bool, 3> periodic{true, true, false};

  double length(int axis) const { return hi[axis] - lo[axis]; }

  // Half lengths for the minimum-image convention; +inf on open axes so that the branch-free
  // correction in minimum_image() never fires there.
  Vec3 half_length() const {
    Vec3 h;
    for (int a = 0; a < 3; ++a)
      h[a] = periodic[a] ? 0.5 * length(a) : std::numeric_limits<double>::infinity();
    return h;
  }
  Vec3 full_length() const {
    Vec3 l;
    for (int a = 0; a < 3; ++a) l[a] = periodic[a] ? length(a) : 0.0;
    return l;
  }
};

// Minimum image of a separation vector for |d| < 1.5 L (particles drift at most a skin outside the box).
inline Vec3 minimum_image(Vec3 d, const Vec3& half, const Vec3& full) {
  for (int a = 0; a < 3; ++a) {
    if (d[a] > half[a]) d[a] -= full[a];
    else if (d[a] < -half[a]) d[a] += full[a];
  }
  return d;
}

} // namespace dosator
