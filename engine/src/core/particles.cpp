#include "dosator/core/particles.hpp"

#include "dosator/contact/parameters.hpp"
#include "dosator/error.hpp"

#include <cmath>
#include <numbers>
#include <tuple>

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
  // Every array grows by one zero entry, so none can be left shorter; force and torque start at zero.
  for_each_field([](const char*, const char*, auto& values) { values.emplace_back(); });
  const std::size_t i = position.size() - 1;
  position[i] = x;
  velocity[i] = fixed ? Vec3{} : v;
  angular_velocity[i] = fixed ? Vec3{} : w;
  radius[i] = r;
  mass[i] = m;
  inverse_mass[i] = fixed ? 0.0 : 1.0 / m;
  inverse_inertia[i] = fixed ? 0.0 : 1.0 / inertia;
  material[i] = mat;
  id[i] = next_id++;
  return i;
}

void Particles::permute(const std::vector<std::uint32_t>& new_to_old) {
  // One scratch array per element type, reused: after a swap it holds the previous array's storage.
  std::tuple<std::vector<Vec3>, std::vector<double>, std::vector<std::uint16_t>, std::vector<std::uint64_t>>
      scratch;
  for_each_field([&](const char*, const char*, auto& values) {
    auto& out = std::get<std::decay_t<decltype(values)>>(scratch);
    const std::size_t n = new_to_old.size();
    out.resize(n);
#pragma omp parallel for schedule(static) // a plain gather: the same values for any split
    for (std::size_t k = 0; k < n; ++k)
      out[k] = values[new_to_old[k]];
    values.swap(out);
  });
}

} // namespace dosator
