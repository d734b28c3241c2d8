// The moving dense packing that the pair-loop tests share (test_simd_pair_loop.cpp, test_pair_schedule.cpp):
// two cohesive materials, the particles of a dense random packing with random materials and motion, and the
// bitwise comparison of their arrays. Both tests compare two runs of the same pair loop exactly, so what
// they share is what makes contacts load, slide, stick and separate within a few hundred steps.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/process/packing.hpp"

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dosator::test {

// Number of doubles (and flags) whose bits differ (0 = identical).
inline std::size_t differing(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) != std::bit_cast<std::uint64_t>(b) ? 1 : 0;
}
inline std::size_t differing(const Vec3& a, const Vec3& b) {
  return differing(a.x, b.x) + differing(a.y, b.y) + differing(a.z, b.z);
}
inline std::size_t differing(const ContactHistory& a, const ContactHistory& b) {
  return differing(a.spring, b.spring) + differing(a.delta_max, b.delta_max) +
         (a.sliding != b.sliding ? 1 : 0);
}
inline std::size_t differing(const PackedHistory& a, const PackedHistory& b) {
  return differing(a.spring, b.spring) + differing(a.delta_max_sliding, b.delta_max_sliding);
}
template <class T>
std::size_t differing(const std::vector<T>& a, const std::vector<T>& b) {
  std::size_t n = a.size() == b.size() ? 0 : 1;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    n += differing(a[k], b[k]);
  return n;
}

// Two materials (so that some pairs mix constants) whose Luding branches are frequent: a shallow plastic
// limit, strong cohesion, low friction, the slip variant `variant`.
inline std::vector<Material> cohesive_materials(SlipVariant variant = SlipVariant::liggghts) {
  Material a, b;
  a.luding.phi_f = 0.002; // plastic limit ~2e-3 R_eff: reached by the packing's larger overlaps
  a.luding.kc = 80.0;
  a.luding.mu_s = 0.3;
  a.luding.mu_d = 0.1;
  a.luding.slip_variant = variant;
  b.luding = a.luding;
  b.luding.k1 = 150.0;
  b.luding.kc = 40.0;
  b.density = 1800.0;
  return {a, b};
}

// Adds the spheres of `packing` to `sim`: material 1 (1800 kg/m3) with probability 0.3, else material 0
// (1539 kg/m3), each velocity component uniform in [-1, 1] m/s and each spin component in [-1e4, 1e4]
// rad/s. Seeded (11): every call adds the same particles.
// only_material >= 0: every particle of that material (the same draws otherwise).
inline void add_moving_particles(Simulation& sim, const Particles& packing, int only_material = -1) {
  Random rng(11);
  auto r = [&] { return 2.0 * rng.uniform() - 1.0; };
  Particles& p = sim.particles();
  for (std::size_t k = 0; k < packing.size(); ++k) {
    auto m = static_cast<std::uint16_t>(rng.uniform() < 0.3 ? 1 : 0);
    if (only_material >= 0) m = static_cast<std::uint16_t>(only_material);
    p.add(packing.position[k], packing.radius[k], m == 1 ? 1800.0 : 1539.0, m, {r(), r(), r()},
          {1e4 * r(), 1e4 * r(), 1e4 * r()});
  }
}

// Values whose bits differ between two simulations' particle arrays (force, torque, position, velocity,
// angular velocity) and pair histories, plus one if their touching-pair counts differ: 0 = the same state.
inline std::size_t differing_state(const Simulation& a, const Simulation& b) {
  const Particles& p = a.particles();
  const Particles& q = b.particles();
  return differing(p.force, q.force) + differing(p.torque, q.torque) + differing(p.position, q.position) +
         differing(p.velocity, q.velocity) + differing(p.angular_velocity, q.angular_velocity) +
         differing(a.neighbour_list().history, b.neighbour_list().history) +
         (a.pair_contact_count() != b.pair_contact_count() ? 1 : 0);
}

} // namespace dosator::test
