#include "dosator/core/wall_candidates.hpp"

#include <algorithm>

namespace dosator {

bool WallCandidates::stale(const std::optional<Vec3>& now, std::size_t n) const {
  if (!current || n != particles || !now || !translation) return true;
  const Vec3 d = *now - *translation;
  return dot(d, d) > 0.25 * skin * skin; // moved by more than skin/2 since the listing
}

void list_wall_candidates(const Wall& wall, const Particles& p, const std::vector<Vec3>& position_at_build,
                          const std::vector<double>& range, const std::vector<std::uint8_t>& touching,
                          double skin, std::size_t block, WallCandidates& out) {
  const std::size_t n = p.size();
  const std::size_t blocks = (n + block - 1) / block;
  out.translation = wall.translation();
  out.skin = skin;
  out.particles = n;
  out.ranged = std::any_of(range.begin(), range.end(), [](double r) { return r > 0.0; });
  out.current = true;
  // Every particle when the list cannot bound the motion: no translation, no list positions, no skin.
  const bool all = !out.translation || position_at_build.size() != n || !(skin > 0.0);
  const double margin = WallCandidates::margin_per_skin * skin;
  std::vector<std::uint8_t> listed(n);
  out.block_start.assign(blocks + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    std::uint32_t count = 0;
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i) {
      listed[i] = all || touching[i] != 0 ||
                  wall.may_touch(position_at_build[i], p.radius[i] + range[p.material[i]] + margin);
      count += listed[i];
    }
    out.block_start[b + 1] = count;
  }
  for (std::size_t b = 0; b < blocks; ++b)
    out.block_start[b + 1] += out.block_start[b];
  out.index.resize(out.block_start[blocks]);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    std::uint32_t k = out.block_start[b];
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i)
      if (listed[i]) out.index[k++] = static_cast<std::uint32_t>(i);
  }
}

} // namespace dosator
