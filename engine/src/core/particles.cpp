#include "dosator/core/particles.hpp"

#include "dosator/contact/parameters.hpp"
#include "dosator/error.hpp"

#include <cmath>
#include <numbers>
#include <type_traits>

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

namespace {
// Particles::permute moves the arrays of these element types; a field of another type would stay unsorted.
template <class V>
constexpr bool permuted_type =
    std::is_same_v<V, std::vector<Vec3>> || std::is_same_v<V, std::vector<double>> ||
    std::is_same_v<V, std::vector<std::uint16_t>> || std::is_same_v<V, std::vector<std::uint64_t>>;
consteval std::size_t permuted_fields() {
  std::size_t n = 0;
  const Particles p{};
  p.for_each_field(
      [&n](const char*, const char*, const auto& v) { n += permuted_type<std::decay_t<decltype(v)>>; });
  return n;
}
static_assert(permuted_fields() == Particles::field_count,
              "a Particles field's type is not in permute's passes");

// The arrays of element type T in new_to_old's order, one scratch array `out` for all of them: after each
// swap it holds the previous array's storage.
template <class T>
void permute_arrays_of(Particles& p, const std::vector<std::uint32_t>& new_to_old, std::vector<T>& out) {
  p.for_each_field([&](const char*, const char*, auto& values) {
    if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<T>>) {
      const std::size_t n = new_to_old.size();
      out.resize(n);
#pragma omp parallel for schedule(static) // a plain gather: the same values for any split
      for (std::size_t k = 0; k < n; ++k)
        out[k] = values[new_to_old[k]];
      values.swap(out);
    }
  });
}

// The same with a scratch of its own, freed on return.
template <class T>
void permute_arrays_of(Particles& p, const std::vector<std::uint32_t>& new_to_old) {
  std::vector<T> out;
  permute_arrays_of(p, new_to_old, out);
}
} // namespace

// One pass per element type, each scratch freed before the next type's: beside the particles a permutation
// holds the largest element type's scratch, not one per type at once (42 B per particle). The neighbour
// list's rebuild lends its positions at build as the Vec3 scratch, so that its peak holds only the 8 B of a
// double array's (bench/RESULTS.md, "32-byte histories" and "A restored list's room").
void Particles::permute(const std::vector<std::uint32_t>& new_to_old) {
  std::vector<Vec3> scratch;
  permute(new_to_old, scratch);
}

void Particles::permute(const std::vector<std::uint32_t>& new_to_old, std::vector<Vec3>& vec3_scratch) {
  permute_arrays_of<Vec3>(*this, new_to_old, vec3_scratch);
  permute_arrays_of<double>(*this, new_to_old);
  permute_arrays_of<std::uint16_t>(*this, new_to_old);
  permute_arrays_of<std::uint64_t>(*this, new_to_old);
}

} // namespace dosator
