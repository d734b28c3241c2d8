#include "dosator/core/cell_grid.hpp"

#include <algorithm>

namespace dosator {

void CellGrid::fit_axis(int a, double origin, double extent, double min_size, bool periodic) {
  cells_[a] = std::max(1, static_cast<int>(std::min(std::floor(extent / min_size), 1.0e6)));
  origin_[a] = origin;
  extent_[a] = extent;
  size_[a] = cells_[a] > 1 ? extent / cells_[a] : std::max(extent, min_size);
  periodic_[a] = periodic;
}

void CellGrid::set_axis(int a, double origin, double size, int count, bool periodic) {
  cells_[a] = count;
  origin_[a] = origin;
  extent_[a] = count * size;
  size_[a] = size;
  periodic_[a] = periodic;
}

void CellGrid::set_cell_count(int a, int count) {
  cells_[a] = count;
  size_[a] = extent_[a] / count;
}

void CellGrid::wrap(std::vector<Vec3>& points) const {
  for (int a = 0; a < 3; ++a) {
    if (!periodic_[a]) continue;
    const double lo = origin_[a], len = extent_[a];
    for (Vec3& x : points) {
      if (x[a] < lo || x[a] >= lo + len) {
        x[a] -= len * std::floor((x[a] - lo) / len);
        if (x[a] >= lo + len) x[a] = lo; // rounding at the upper face
      }
    }
  }
}

CellBins CellGrid::bin(const std::vector<Vec3>& points) const {
  const std::size_t n = points.size(), ncell = cell_count();
  std::vector<std::uint32_t> cell_of(n);
  CellBins bins;
  bins.cell_start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = static_cast<std::uint32_t>(index_of(points[i]));
    ++bins.cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c)
    bins.cell_start[c + 1] += bins.cell_start[c];
  bins.order.assign(n, 0);
  std::vector<std::uint32_t> fill(bins.cell_start.begin(), bins.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    bins.order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  return bins;
}

} // namespace dosator
