// The particles a wall may touch before its list of them is made again: the wall loop visits those alone
// (the floor touches one layer of a bed, the tube a ring around it; every other particle used to cost a
// bounding test and, for a plane, a distance each step).
//
// Why the list is enough (the same contacts, in the same order, as testing every particle every step):
// particle i is listed when the wall, placed where it is at the listing, may touch (Wall::may_touch) a
// sphere of radius R_i + range + margin about i's position at the neighbour list's build, margin = 1.01 x
// skin. Until the list is rebuilt a particle stays within skin/2 of that position (NeighbourList's rule),
// and the wall is listed again whenever it has translated by more than skin/2 since (Wall::translation), so
// the particle moves at most skin relative to the wall. A sphere of radius R_i + range at the displaced
// position lies inside the listed sphere, which the wall does not touch; the 1 % covers the rounding of the
// bounding tests. A particle still holding wall history is listed as well, so that the wall loop drops it
// exactly as before. A wall whose motion is not a translation lists every particle.
#pragma once
#include "dosator/core/particles.hpp"
#include "dosator/core/vec3.hpp"
#include "dosator/core/walls.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace dosator {

struct WallCandidates {
  std::vector<std::uint32_t> index;       // listed particles, ascending
  std::vector<std::uint32_t> block_start; // [block of `block` particles] first entry of index; blocks + 1
  std::optional<Vec3> translation;        // the wall's at the listing
  double skin = 0.0;                      // the neighbour list's at the listing
  std::size_t particles = 0;              // particle count at the listing
  bool ranged = false;                    // a cohesion range in one of the wall's pair-table entries
  bool current = false;                   // false: list again before the next use (set by the simulation)

  static constexpr double margin_per_skin = 1.01;
  // Whether the list no longer covers the wall placed at `now` (see above); always for a wall that does
  // not translate, so that every particle is listed every step.
  bool stale(const std::optional<Vec3>& now, std::size_t n) const;
  std::size_t bytes() const { return (index.capacity() + block_start.capacity()) * sizeof(std::uint32_t); }
};

// Lists wall's candidates among the particles (above). position_at_build: the neighbour list's positions
// (size of the particles, else every particle is listed); range[a]: the cohesion range of material a's
// entry with this wall [m]; touching[i] != 0 while i holds history with the wall; skin: the list's.
// Listed per block of `block` particles in parallel; the result does not depend on the thread count.
void list_wall_candidates(const Wall& wall, const Particles& particles,
                          const std::vector<Vec3>& position_at_build, const std::vector<double>& range,
                          const std::vector<std::uint8_t>& touching, double skin, std::size_t block,
                          WallCandidates& out);

} // namespace dosator
