// Particles as structure of arrays: one array per property, SI units, double precision.
#pragma once
#include "dosator/core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace dosator {

struct Particles {
  std::vector<Vec3> position;         // centre [m]
  std::vector<Vec3> velocity;         // [m/s]
  std::vector<Vec3> angular_velocity; // [rad/s]
  std::vector<Vec3> force;            // interaction forces of the current step: contacts, walls, drag [N]
  std::vector<Vec3> torque;           // [N m]
  std::vector<double> radius;         // [m]
  std::vector<double> mass;           // [kg]; enters m_eff even for fixed particles (Eq. 8)
  std::vector<double> inverse_mass;   // [1/kg]; 0 for a particle held fixed in space
  std::vector<double> inverse_inertia; // 1 / (2/5 m R^2) [1/(kg m^2)]; 0 when fixed
  std::vector<std::uint16_t> material; // index into the simulation's material table
  std::vector<std::uint64_t> id;       // stable identity; the array order changes with spatial sorting

  std::size_t size() const { return position.size(); }

  // Appends a solid sphere of the given density and returns its index. Throws InputError on a bad value.
  std::size_t add(const Vec3& x, double radius, double density, std::uint16_t material = 0,
                  const Vec3& v = {}, const Vec3& w = {}, bool fixed = false);

  // Reorders every array so that new index k holds the particle formerly at new_to_old[k].
  void permute(const std::vector<std::uint32_t>& new_to_old);

  std::uint64_t next_id = 0;
};

} // namespace dosator
