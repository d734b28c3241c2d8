// Particles as structure of arrays: one array per property, SI units, double precision.
#pragma once
#include "dosator/core/vec3.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dosator {

struct Particles {
  std::vector<Vec3> position;          // centre [m]
  std::vector<Vec3> velocity;          // [m/s]
  std::vector<Vec3> angular_velocity;  // [rad/s]
  std::vector<Vec3> force;             // interaction forces of the current step: contacts, walls, drag [N]
  std::vector<Vec3> torque;            // [N m]
  std::vector<double> radius;          // [m]
  std::vector<double> mass;            // [kg]; enters m_eff even for fixed particles (Eq. 8)
  std::vector<double> inverse_mass;    // [1/kg]; 0 for a particle held fixed in space
  std::vector<double> inverse_inertia; // 1 / (2/5 m R^2) [1/(kg m^2)]; 0 when fixed
  std::vector<std::uint16_t> material; // index into the simulation's material table
  std::vector<std::uint64_t> id;       // stable identity; the array order changes with spatial sorting

  std::uint64_t next_id = 0;

  // The per-particle arrays above, the one list of them: code that treats every array alike (reordering,
  // state files, length checks) goes through for_each_field, so a new array is added here and nowhere else.
  static constexpr std::size_t field_count = 11;

  // Calls visit(name, unit, array) for each per-particle array, in declaration order. `name` is the
  // array's name in state files (/particles/<name>, docs/file-formats.md) and `unit` its unit ("" for
  // indices); both are part of the file format: do not rename or reorder.
  template <class Visitor>
  constexpr void for_each_field(Visitor&& visit) {
    visit_fields(*this, visit);
  }
  template <class Visitor>
  constexpr void for_each_field(Visitor&& visit) const {
    visit_fields(*this, visit);
  }

  std::size_t size() const { return position.size(); }

  // Appends a solid sphere of the given density and returns its index. Throws InputError on a bad value.
  std::size_t add(const Vec3& x, double radius, double density, std::uint16_t material = 0,
                  const Vec3& v = {}, const Vec3& w = {}, bool fixed = false);

  // Reorders every array so that new index k holds the particle formerly at new_to_old[k]. A shorter
  // new_to_old (distinct indices) keeps only the particles it names, in its order.
  void permute(const std::vector<std::uint32_t>& new_to_old);
  // The same, with `vec3_scratch` (not one of the particles' arrays) lent as the permutation's only scratch:
  // its storage becomes one of the Vec3 arrays' and it returns holding one of their previous arrays
  // (new_to_old.size() elements, values unspecified); the other arrays are copied back through it. A caller
  // with a Vec3 array that is dead while the particles move (the neighbour list's positions at build) saves
  // the 24 B per particle such a scratch would take at the rebuild's peak, and the permutation allocates
  // nothing.
  void permute(const std::vector<std::uint32_t>& new_to_old, std::vector<Vec3>& vec3_scratch);

private:
  template <class Self, class Visitor>
  static constexpr void visit_fields(Self& p, Visitor& visit) {
    visit("position", "m", p.position);
    visit("velocity", "m/s", p.velocity);
    visit("angular_velocity", "rad/s", p.angular_velocity);
    visit("force", "N", p.force);
    visit("torque", "N m", p.torque);
    visit("radius", "m", p.radius);
    visit("mass", "kg", p.mass);
    visit("inverse_mass", "1/kg", p.inverse_mass);
    visit("inverse_inertia", "1/(kg m^2)", p.inverse_inertia);
    visit("material", "", p.material);
    visit("id", "", p.id);
  }
};

// A new array must be listed in all three places or the build fails: the struct is field_count arrays and
// next_id, nothing else (every std::vector<T> has the same size), and visit_fields visits field_count arrays.
static_assert(sizeof(Particles) ==
                  Particles::field_count * sizeof(std::vector<double>) + sizeof(std::uint64_t),
              "Particles gained or lost a member: list it in Particles::visit_fields and field_count");

namespace detail {
consteval std::size_t visited_particle_fields() {
  std::size_t n = 0;
  const Particles p{};
  p.for_each_field([&n](const char*, const char*, const auto&) { ++n; });
  return n;
}
} // namespace detail
static_assert(detail::visited_particle_fields() == Particles::field_count,
              "Particles::visit_fields and Particles::field_count disagree");

} // namespace dosator
