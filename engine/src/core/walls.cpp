#include "dosator/core/walls.hpp"

#include "dosator/error.hpp"

#include <cmath>

namespace dosator {

PlaneWall::PlaneWall(const Vec3& point, const Vec3& normal, const Vec3& velocity)
    : origin_(point), point_(point), velocity_(velocity) {
  const double len = norm(normal);
  if (!(len > 0.0) || !std::isfinite(len)) throw InputError("plane wall: normal must be a non-zero finite vector");
  normal_ = (1.0 / len) * normal;
  name = "plane";
}

} // namespace dosator
