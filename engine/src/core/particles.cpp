#include "dosator/core/particles.hpp"

#include "dosator/contact/parameters.hpp"
#include "dosator/error.hpp"

#include <bit>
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

// The Vec3 arrays in new_to_old's order, through one scratch array `out`: after each swap it holds the
// previous array's storage.
void permute_vec3_arrays(Particles& p, const std::vector<std::uint32_t>& new_to_old, std::vector<Vec3>& out) {
  p.for_each_field([&](const char*, const char*, auto& values) {
    if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<Vec3>>) {
      const std::size_t n = new_to_old.size();
      out.resize(n);
#pragma omp parallel for schedule(static) // a plain gather: the same values for any split
      for (std::size_t k = 0; k < n; ++k)
        out[k] = values[new_to_old[k]];
      values.swap(out);
    }
  });
}

// A scalar field's element held in a double's 8 bytes (std::bit_cast both ways: the bits are only moved,
// never computed with, so any pattern, a NaN's included, comes back as it went).
template <class T>
double as_lane(T v) {
  if constexpr (std::is_same_v<T, double>)
    return v;
  else
    return std::bit_cast<double>(static_cast<std::uint64_t>(v));
}
template <class T>
T from_lane(double d) {
  if constexpr (std::is_same_v<T, double>)
    return d;
  else
    return static_cast<T>(std::bit_cast<std::uint64_t>(d));
}

// The scalar arrays (double, uint16, uint64) in new_to_old's order, each gathered into the x lanes of the
// Vec3 scratch and copied back into its own storage: no scratch of their own (8 B per particle allocated
// and freed at every rebuild, which left resident holes in glibc's heap: bench/RESULTS.md, "The rebuild's
// scratch kept"). A shorter new_to_old shrinks them.
void permute_scalar_arrays(Particles& p, const std::vector<std::uint32_t>& new_to_old,
                           std::vector<Vec3>& scratch) {
  const std::size_t n = new_to_old.size();
  scratch.resize(n);
  p.for_each_field([&](const char*, const char*, auto& values) {
    using V = std::decay_t<decltype(values)>;
    if constexpr (!std::is_same_v<V, std::vector<Vec3>>) {
      using T = typename V::value_type;
#pragma omp parallel for schedule(static) // a plain gather: the same values for any split
      for (std::size_t k = 0; k < n; ++k)
        scratch[k].x = as_lane(values[new_to_old[k]]);
      values.resize(n);
#pragma omp parallel for schedule(static)
      for (std::size_t k = 0; k < n; ++k)
        values[k] = from_lane<T>(scratch[k].x);
    }
  });
}
} // namespace

// The Vec3 arrays swap with one scratch array, the others are copied back through it: beside the
// particles a permutation holds one Vec3 array (24 B per particle). The neighbour list's rebuild lends
// its positions at build as that scratch (bench/RESULTS.md, "A restored list's room" and "The rebuild's
// scratch kept"), so that the rebuild allocates none.
void Particles::permute(const std::vector<std::uint32_t>& new_to_old) {
  std::vector<Vec3> scratch;
  permute(new_to_old, scratch);
}

void Particles::permute(const std::vector<std::uint32_t>& new_to_old, std::vector<Vec3>& vec3_scratch) {
  permute_vec3_arrays(*this, new_to_old, vec3_scratch);
  permute_scalar_arrays(*this, new_to_old, vec3_scratch);
}

} // namespace dosator
