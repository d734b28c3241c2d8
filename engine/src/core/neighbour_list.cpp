#include "dosator/core/neighbour_list.hpp"

#include "dosator/error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dosator {

bool NeighbourList::needs_rebuild(const Particles& p) const {
  if (position_at_build.size() != p.size() || row_start.size() != p.size() + 1) return true;
  const double limit2 = 0.25 * skin * skin;
  bool rebuild = false;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(|| : rebuild)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p.position[i] - position_at_build[i];
    rebuild = rebuild || dot(d, d) > limit2;
  }
  return rebuild;
}

const ContactHistory* NeighbourList::find(std::uint32_t i, std::uint32_t j, bool& flipped) const {
  if (row_start.size() < 2) return nullptr;
  for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k)
    if (partner[k] == j) {
      flipped = false;
      return &history[k];
    }
  for (std::uint32_t k = row_start[j]; k < row_start[j + 1]; ++k)
    if (partner[k] == i) {
      flipped = true;
      return &history[k];
    }
  return nullptr;
}

namespace {

CellGrid make_grid(const Particles& p, const Box& box, double cutoff) {
  CellGrid g;
  for (int a = 0; a < 3; ++a) {
    double lo, extent;
    if (box.periodic[a]) {
      lo = box.lo[a];
      extent = box.length(a);
      const int n = static_cast<int>(std::floor(extent / cutoff));
      if (n < 3) {
        std::ostringstream msg;
        msg << "box: periodic axis " << "xyz"[a] << " has length " << extent << " m, shorter than 3 cutoffs ("
            << 3 * cutoff << " m = 3 x (largest diameter + skin)); enlarge the box or make the axis non-periodic";
        throw InputError(msg.str());
      }
      g.cells[a] = n;
    } else {
      double mn = 0.0, mx = 0.0;
      if (p.size() > 0) {
        mn = mx = p.position[0][a];
        for (const Vec3& x : p.position) {
          mn = std::min(mn, x[a]);
          mx = std::max(mx, x[a]);
        }
      }
      lo = mn;
      extent = mx - mn;
      g.cells[a] = std::max(1, static_cast<int>(std::min(std::floor(extent / cutoff), 1.0e6)));
    }
    g.origin[a] = lo;
    g.cell_size[a] = g.cells[a] > 1 ? extent / g.cells[a] : std::max(extent, cutoff);
  }
  // Slabs along x, one cell column each. A periodic ring needs an even count >= 4 so that even and odd
  // slabs never share particles; an odd periodic count merges to one fewer (larger) cell columns.
  if (box.periodic[0]) {
    if (g.cells[0] % 2 == 1 && g.cells[0] >= 5) {
      g.cells[0] -= 1;
      g.cell_size[0] = box.length(0) / g.cells[0];
    }
    g.slab_count = g.cells[0] % 2 == 0 ? g.cells[0] : 1;
  } else {
    g.slab_count = g.cells[0];
  }
  return g;
}

int cell_coordinate(double x, double origin, double size, int n, bool periodic) {
  int c = static_cast<int>(std::floor((x - origin) / size));
  if (periodic) {
    c %= n;
    if (c < 0) c += n;
  } else {
    c = std::clamp(c, 0, n - 1);
  }
  return c;
}

} // namespace

void rebuild_neighbour_list(Particles& p, const Box& box, double skin, NeighbourList& list,
                            std::vector<std::uint32_t>& new_to_old) {
  const std::size_t n = p.size();
  // Wrap periodic coordinates into the box (positions are continuous between builds).
  for (int a = 0; a < 3; ++a) {
    if (!box.periodic[a]) continue;
    const double lo = box.lo[a], len = box.length(a);
    for (Vec3& x : p.position) {
      if (x[a] < lo || x[a] >= lo + len) {
        x[a] -= len * std::floor((x[a] - lo) / len);
        if (x[a] >= lo + len) x[a] = lo; // rounding at the upper face
      }
    }
  }
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  const double cutoff = 2.0 * r_max + skin;
  const CellGrid g = make_grid(p, box, cutoff);
  const int nx = g.cells[0], ny = g.cells[1], nz = g.cells[2];
  const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;

  // Counting sort by cell (x slowest); stable, so the order is a pure function of the state.
  std::vector<std::uint32_t> cell_of(n);
  std::vector<std::uint32_t> cell_start(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.position[i];
    const int cx = cell_coordinate(x.x, g.origin.x, g.cell_size.x, nx, box.periodic[0]);
    const int cy = cell_coordinate(x.y, g.origin.y, g.cell_size.y, ny, box.periodic[1]);
    const int cz = cell_coordinate(x.z, g.origin.z, g.cell_size.z, nz, box.periodic[2]);
    cell_of[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(cx) * ny + cy) * nz + cz);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  new_to_old.assign(n, 0);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) new_to_old[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  std::vector<std::uint32_t> old_to_new(n);
  for (std::size_t k = 0; k < n; ++k) old_to_new[new_to_old[k]] = static_cast<std::uint32_t>(k);
  p.permute(new_to_old);

  // Slab of each (new) particle and slab ranges.
  const int slabs = g.slab_count;
  const std::size_t cells_per_column = static_cast<std::size_t>(ny) * nz;
  NeighbourList next;
  next.slab_start.assign(slabs + 1, 0);
  for (int s = 0; s <= slabs; ++s) {
    const std::size_t column = slabs == 1 ? (s == 0 ? 0 : nx) : static_cast<std::size_t>(s);
    next.slab_start[s] = cell_start[column * cells_per_column];
  }
  // Ownership of a pair (whose row lists it): within one slab the lower index; across slabs the particle of
  // slab s owns its pairs with slab s+1 (cyclically on a periodic ring). With slabs = cell columns and
  // particles sorted by cell (x slowest), that means: skip column x-1, take all of column x+1, and in
  // column x (or everywhere when there is one slab) keep j > i, i.e. cells after i's own cell entirely,
  // its own cell from i+1 on. The same pairs in the same order as testing every candidate, at half the cost.
  const Vec3 half = box.half_length(), full = box.full_length();
  // The 27-cell stencil; periodic neighbours wrap, open axes clip. n >= 3 on periodic axes, so the
  // stencil never visits a cell twice.
  auto visit = [&](std::uint32_t i, auto&& emit) {
    const Vec3& xi = p.position[i];
    const int cx = cell_coordinate(xi.x, g.origin.x, g.cell_size.x, nx, box.periodic[0]);
    const int cy = cell_coordinate(xi.y, g.origin.y, g.cell_size.y, ny, box.periodic[1]);
    const int cz = cell_coordinate(xi.z, g.origin.z, g.cell_size.z, nz, box.periodic[2]);
    const std::size_t own_cell = (static_cast<std::size_t>(cx) * ny + cy) * nz + cz;
    for (int dx = slabs > 1 ? 0 : -1; dx <= 1; ++dx) {
      const bool by_index = dx == 0 || slabs == 1;
      int x = cx + dx;
      if (x < 0 || x >= nx) {
        if (!box.periodic[0]) continue;
        x = (x + nx) % nx;
      }
      for (int dy = -1; dy <= 1; ++dy) {
        int y = cy + dy;
        if (y < 0 || y >= ny) {
          if (!box.periodic[1]) continue;
          y = (y + ny) % ny;
        }
        for (int dz = -1; dz <= 1; ++dz) {
          int z = cz + dz;
          if (z < 0 || z >= nz) {
            if (!box.periodic[2]) continue;
            z = (z + nz) % nz;
          }
          const std::size_t cell = (static_cast<std::size_t>(x) * ny + y) * nz + z;
          std::uint32_t first = cell_start[cell];
          if (by_index) {
            if (cell < own_cell) continue;
            if (cell == own_cell) first = i + 1;
          }
          for (std::uint32_t j = first; j < cell_start[cell + 1]; ++j) {
            const Vec3 d = minimum_image(xi - p.position[j], half, full);
            const double reach = p.radius[i] + p.radius[j] + skin;
            if (dot(d, d) < reach * reach) emit(j);
          }
        }
      }
    }
  };

  next.row_start.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    visit(static_cast<std::uint32_t>(i), [&](std::uint32_t) { ++count; });
    next.row_start[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) next.row_start[i + 1] += next.row_start[i];
  next.partner.resize(next.row_start[n]);
  next.history.assign(next.row_start[n], ContactHistory{});
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = next.row_start[i];
    visit(static_cast<std::uint32_t>(i), [&](std::uint32_t j) { next.partner[k++] = j; });
    // Carry history over from the previous list (old indices via the permutation).
    const bool had_list = list.row_start.size() == n + 1;
    if (!had_list) continue;
    for (std::uint32_t e = next.row_start[i]; e < next.row_start[i + 1]; ++e) {
      bool flipped = false;
      const ContactHistory* h = list.find(new_to_old[i], new_to_old[next.partner[e]], flipped);
      if (h == nullptr) continue;
      next.history[e] = *h;
      if (flipped) next.history[e].spring = -h->spring;
    }
  }
  next.position_at_build = p.position;
  next.skin = skin;
  next.builds = list.builds + 1;
  list = std::move(next);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p, const Box& box,
                                                                       double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const Vec3 half = box.half_length(), full = box.full_length();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const Vec3 d = minimum_image(p.position[i] - p.position[j], half, full);
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (dot(d, d) < reach * reach) pairs.emplace_back(i, j);
    }
  return pairs;
}

} // namespace dosator
