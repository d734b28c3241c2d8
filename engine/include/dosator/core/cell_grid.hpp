// Uniform cell grid over a box, periodic or open per axis: the one cell bookkeeping of the neighbour list,
// the dense packing and the bed insertion.
//
// Cells are numbered with x slowest, z fastest. On a periodic axis, coordinates wrap; on an open axis they
// clamp to the edge cells, so points outside an open axis's extent fall into its first or last cell.
// Callers that need every candidate pair within a distance make the cells at least that large: then any
// two points closer than it lie in the same or in adjacent cells.
#pragma once
#include "dosator/core/vec3.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dosator {

// A stable counting sort of points into cells, in CSR form: the points of cell c are
// order[cell_start[c] .. cell_start[c+1]), in their original order. `order` maps a sorted position to the
// point's original index (new_to_old).
struct CellBins {
  std::vector<std::uint32_t> cell_start; // cell_count() + 1 offsets
  std::vector<std::uint32_t> order;
  std::vector<std::uint32_t> counts; // the threads' counts per cell but the last's (the sort's scratch)
};

class CellGrid {
public:
  using Coordinates = std::array<int, 3>;

  // Axis a spans [origin, origin + extent): as many cells as fit with a size of at least min_size (at
  // least 1, at most 10^6), each extent / count long (one cell of max(extent, min_size) when only one
  // fits, so that a zero extent still has a positive size). On a periodic axis `extent` is the period.
  void fit_axis(int a, double origin, double extent, double min_size, bool periodic);
  // Axis a: `count` cells of `size` from `origin` (extent count * size).
  void set_axis(int a, double origin, double size, int count, bool periodic);
  // Re-divides axis a's extent into `count` cells (e.g. to merge an odd periodic ring to an even count).
  void set_cell_count(int a, int count);

  int cells(int a) const { return cells_[a]; }
  double cell_size(int a) const { return size_[a]; }
  bool periodic(int a) const { return periodic_[a]; }
  std::size_t cell_count() const {
    return static_cast<std::size_t>(cells_[0]) * static_cast<std::size_t>(cells_[1]) *
           static_cast<std::size_t>(cells_[2]);
  }

  // Cell coordinate of x along axis a: floor((x - origin) / size), wrapped on a periodic axis, clamped
  // on an open one.
  int coordinate(int a, double x) const {
    int c = static_cast<int>(std::floor((x - origin_[a]) / size_[a]));
    if (periodic_[a]) {
      c %= cells_[a];
      if (c < 0) c += cells_[a];
    } else {
      c = c < 0 ? 0 : (c >= cells_[a] ? cells_[a] - 1 : c);
    }
    return c;
  }
  Coordinates coordinates(const Vec3& x) const {
    return {coordinate(0, x.x), coordinate(1, x.y), coordinate(2, x.z)};
  }
  // Cell of a point known to lie inside the grid's extent: floor clamped to [0, cells - 1] on every axis,
  // so that a point within rounding of a periodic axis's upper face stays in the last cell (coordinates()
  // wraps it to the first; both are neighbours of the same cells up to that rounding).
  Coordinates coordinates_inside(const Vec3& x) const {
    Coordinates c{};
    for (int a = 0; a < 3; ++a) {
      const int k = static_cast<int>(std::floor((x[a] - origin_[a]) / size_[a]));
      c[a] = k < 0 ? 0 : (k >= cells_[a] ? cells_[a] - 1 : k);
    }
    return c;
  }
  std::size_t index(const Coordinates& c) const {
    return (static_cast<std::size_t>(c[0]) * static_cast<std::size_t>(cells_[1]) +
            static_cast<std::size_t>(c[1])) *
               static_cast<std::size_t>(cells_[2]) +
           static_cast<std::size_t>(c[2]);
  }
  std::size_t index_of(const Vec3& x) const { return index(coordinates(x)); }

  // Moves points into [origin, origin + extent) on every periodic axis (open axes untouched).
  void wrap(std::vector<Vec3>& points) const;

  // Stable counting sort of the points by index_of().
  CellBins bin(const std::vector<Vec3>& points) const;
  // The same into `bins`, whose arrays are refilled in place: a caller that sorts often (the neighbour
  // list's rebuild) allocates nothing once their sizes have settled (bench/RESULTS.md, "The rebuild's
  // scratch kept").
  void bin(const std::vector<Vec3>& points, CellBins& bins) const;

  // Visits the cells at offsets (dx, dy, dz) in {-1, 0, 1}^3 around cell c, in lexicographic offset order
  // (dx slowest), as visit(cell index, offset). Periodic axes wrap; open axes clip at their edges (up to
  // 27 cells, fewer at open edges). Each distinct cell once: on a periodic axis of one cell the offsets
  // -1 and +1 are skipped, on one of two cells the offset +1 (the same cell as -1). With first_dx = 0 only
  // the offsets dx >= 0 are visited (the x-forward half the slab-owned neighbour list needs).
  template <class Visit>
  void for_each_neighbour_cell(const Coordinates& c, Visit&& visit, int first_dx = -1) const {
    for (int dx = first_dx; dx <= 1; ++dx) {
      int x = 0;
      if (!neighbour(0, c[0], dx, first_dx, x)) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int y = 0;
        if (!neighbour(1, c[1], dy, -1, y)) continue;
        for (int dz = -1; dz <= 1; ++dz) {
          int z = 0;
          if (!neighbour(2, c[2], dz, -1, z)) continue;
          visit(index({x, y, z}), Coordinates{dx, dy, dz});
        }
      }
    }
  }

private:
  // Coordinate `out` of the neighbour at offset d of coordinate c on axis a, whose offsets start at
  // `first`; false if there is none (outside an open axis) or it repeats the cell of a smaller offset
  // (periodic axis of fewer than 3 cells).
  bool neighbour(int a, int c, int d, int first, int& out) const {
    const int n = cells_[a];
    out = c + d;
    if (out >= 0 && out < n) return !(periodic_[a] && n == 2 && d == 1 && first == -1);
    if (!periodic_[a] || n == 1) return false;
    out = (out + n) % n;
    return !(n == 2 && d == 1 && first == -1);
  }

  std::array<int, 3> cells_{1, 1, 1};
  std::array<double, 3> origin_{0.0, 0.0, 0.0};
  std::array<double, 3> extent_{0.0, 0.0, 0.0};
  std::array<double, 3> size_{1.0, 1.0, 1.0};
  std::array<bool, 3> periodic_{false, false, false};
};

} // namespace dosator
