#include "dosator/core/particles.hpp"

#include "dosator/error.hpp"
#include "dosator/contact/parameters.hpp"

#include <cmath>
#include <numbers>

namespace dosator {

std::size_t Particles::add(const Vec3& x, double r, double density, std::uint16_t mat, const Vec3& v,
                           const Vec3& w, bool fixed) {
  require_positive(r, "particle", "radius");
  require_positive(density, "particle", "density");
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(x[a]) || !std::isfinite(v[a]) || !std::isfinite(w[a]))
      throw InputError("particle: position, velocity and angular velocity must be finite");
  const double m = density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
  const double inertia = 0.4 * m * r * r; // solid sphere
  position.push_back(x);
  velocity.push_back(fixed ? Vec3{} : v);
  angular_velocity.push_back(fixed ? Vec3{} : w);
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inverse_mass.push_back(fixed ? 0.0 : 1.0 / m);
  inverse_inertia.push_back(fixed ? 0.0 : 1.0 / inertia);
  material.push_back(mat);
  id.push_back(next_id++);
  return position.size() - 1;
}

namespace {
template <class T>
void apply(std::vector<T>& v, const std::vector<std::uint32_t>& new_to_old, std::vector<T>& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) scratch[k] = v[new_to_old[k]];
  v.swap(scratch);
}
} // namespace

void Particles::permute(const std::vector<std::uint32_t>& new_to_old) {
  std::vector<Vec3> sv;
  std::vector<double> sd;
  apply(position, new_to_old, sv);
  apply(velocity, new_to_old, sv);
  apply(angular_velocity, new_to_old, sv);
  apply(force, new_to_old, sv);
  apply(torque, new_to_old, sv);
  apply(radius, new_to_old, sd);
  apply(mass, new_to_old, sd);
  apply(inverse_mass, new_to_old, sd);
  apply(inverse_inertia, new_to_old, sd);
  std::vector<std::uint16_t> s16;
  apply(material, new_to_old, s16);
  std::vector<std::uint64_t> s64;
  apply(id, new_to_old, s64);
}

} // namespace dosator
