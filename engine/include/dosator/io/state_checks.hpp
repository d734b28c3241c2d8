// Semantic checks of particles read from a file (a bed, a checkpoint): what the integrity seal cannot know.
// A sealed file is the file dosator wrote, but a file sealed later (`dosator seal` of a file made elsewhere)
// or a writer's logic error can still hold particles that no simulation could have produced. Each check
// names the file, the field, the particle (array index and id) and the value (docs/file-formats.md).
#pragma once
#include "dosator/core/particles.hpp"

#include <optional>
#include <string>
#include <vector>

namespace dosator {

// Where the particles of a bed-shaped box may be and what they are made of.
struct ParticleLimits {
  double box_x = 0, box_y = 0;   // periodic sides of the box, which starts at x = y = 0 [m]
  double floor_z = 0;            // every centre lies above the floor [m]
  std::optional<double> top_z;   // and at or below this height (a bed trimmed at its height) [m]
  std::vector<double> densities; // density of each material index a particle may have [kg/m^3]
};

// Relative tolerance of the mass, inverse mass and inverse inertia checks. Particles::add computes
// m = rho (4/3) pi r^3, 1/m and 1/(2/5 m r^2) in one fixed order, and the check evaluates the same
// expressions: for the density the particles were made with the difference is 0 (inverses: at most one
// rounding of the product, 2^-52). 1e-12 admits a file density that differs from the particles' by up to
// 1e-12 relative (densities that equal, as LIGGGHTS prints them, are one density: issue 14) and no flip of
// any of the upper 40 of the 52 mantissa bits, the exponent or the sign.
inline constexpr double particle_relative_tolerance = 1e-12;

// InputError "<file>: /particles/<field>[<index>] (id <id>) = <value>: <what is wrong>" for the first
// particle that is not finite, outside the box, of a non-positive or inconsistent radius, mass, inverse mass
// or inverse inertia, of an undefined material, or whose id is repeated or not below next_id.
// Periodic axes: a centre lies within a quarter box side of [0, side): particles drift out of the box
// between neighbour-list rebuilds (which wrap them back), and minimum_image (core/box.hpp) is exact for
// separations below 1.5 sides, which two such centres cannot exceed.
void check_particles(const Particles& p, const ParticleLimits& limits, const std::string& file);

} // namespace dosator
