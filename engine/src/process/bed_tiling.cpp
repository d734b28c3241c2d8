#include "dosator/process/bed_tiling.hpp"

#include "dosator/error.hpp"

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace dosator {

namespace {

// The tiled particles in copy-major order (copy t holds particles t n .. t n + n - 1), unsorted.
Particles tile_particles(const Particles& p, int nx, int ny, double lx, double ly) {
  const std::size_t n = p.size();
  const std::size_t copies = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<std::uint32_t> source(n * copies);
  for (std::size_t k = 0; k < source.size(); ++k)
    source[k] = static_cast<std::uint32_t>(k % n);
  Particles out = p;
  out.permute(source); // a gather: every copy holds the bed's values
  for (std::size_t t = 0; t < copies; ++t) {
    const std::size_t tx = t % static_cast<std::size_t>(nx), ty = t / static_cast<std::size_t>(nx);
    const Vec3 shift{static_cast<double>(tx) * lx, static_cast<double>(ty) * ly, 0.0};
    for (std::size_t a = 0; a < n; ++a) {
      out.position[t * n + a] += shift;
      out.id[t * n + a] = p.id[a] + t * p.next_id;
    }
  }
  out.next_id = p.next_id * copies;
  return out;
}

} // namespace

BedFile tile_bed(const BedFile& bed, int nx, int ny, const std::string& source) {
  constexpr int max_copies = 64;
  if (nx < 1 || nx > max_copies || ny < 1 || ny > max_copies)
    throw InputError("tile-bed: copies " + std::to_string(nx) + " x " + std::to_string(ny) +
                     ": each must be 1 to " + std::to_string(max_copies));
  const Simulation::State& s = bed.state;
  const std::size_t n = s.particles.size();
  const auto copies = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  if (n * copies >= std::numeric_limits<std::uint32_t>::max())
    throw InputError("tile-bed: " + std::to_string(n) + " particles x " + std::to_string(copies) +
                     " copies exceed the 2^32 particles of a pair list");
  BedFile out = bed;
  out.box_x = nx * bed.box_x;
  out.box_y = ny * bed.box_y;
  Simulation::State& t = out.state;
  t.particles = tile_particles(s.particles, nx, ny, bed.box_x, bed.box_y);
  // The pair list of the larger box, histories carried pair by pair: a tiled pair (i, j) is the bed's pair
  // (i mod n, j mod n) at the same separation, since a list's cutoff is far below half the bed's box
  // (rebuild_neighbour_list requires 3 cutoffs per periodic side), so each pair has one image within it.
  Box box;
  box.hi = {out.box_x, out.box_y, 0.0};
  box.periodic = {true, true, false};
  t.list = NeighbourList{};
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(t.particles, box, s.list.skin, t.list, new_to_old, s.list.reach);
  std::vector<std::uint32_t> in_bed(new_to_old.size());
  for (std::size_t k = 0; k < in_bed.size(); ++k)
    in_bed[k] = static_cast<std::uint32_t>(new_to_old[k] % n);
  carry_history(s.list, in_bed, t.list);
  t.list.builds = s.list.builds;
  for (std::size_t g = 0; g < s.wall_history.size(); ++g) {
    if (s.wall_history[g].empty()) continue; // a slot without histories stays so
    SlotHistories slot(in_bed.size());
    for (std::size_t k = 0; k < in_bed.size(); ++k) {
      const ContactHistory h = s.wall_history[g][in_bed[k]];
      if (!zero_bits(h)) slot.push_back(k, h);
    }
    t.wall_history[g] = std::move(slot);
  }
  out.other_text["tiled_from"] = source;
  // Copies of the settled bed: a tiled bed tiled again holds the product.
  for (auto [key, n_copies] : {std::pair{"tiles_x", nx}, std::pair{"tiles_y", ny}}) {
    const auto it = bed.other_numbers.find(key);
    out.other_numbers[key] = n_copies * (it == bed.other_numbers.end() ? 1.0 : it->second);
  }
  if (out.config)
    *out.config += "\n# tiled " + std::to_string(nx) + " x " + std::to_string(ny) +
                   " by dosator tile-bed from " + source + ": the box is tiles_x box_x by tiles_y box_y\n";
  return out;
}

} // namespace dosator
