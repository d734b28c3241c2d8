#include "dosator/core/cell_grid.hpp"

#include <algorithm>
#include <omp.h>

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

// Per point, the axes in turn: the same operations on every point as a serial loop, so any static split
// of the points gives the same bits.
void CellGrid::wrap(std::vector<Vec3>& points) const {
  if (!periodic_[0] && !periodic_[1] && !periodic_[2]) return;
  const std::size_t n = points.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3& x = points[i];
    for (int a = 0; a < 3; ++a) {
      const double lo = origin_[a], len = extent_[a];
      if (!periodic_[a] || (x[a] >= lo && x[a] < lo + len)) continue;
      x[a] -= len * std::floor((x[a] - lo) / len);
      if (x[a] >= lo + len) x[a] = lo; // rounding at the upper face
    }
  }
}

namespace {

// Thread t of `threads` takes the points [n t / threads, n (t + 1) / threads): contiguous static blocks in
// thread order, so that the points each thread meets come in their original order.
std::size_t block_begin(std::size_t n, std::size_t t, std::size_t threads) {
  return n * t / threads;
}

// row[t][c], the points of cell c in thread t's block, becomes the first sorted position of those points:
// the cells in order, within a cell the threads in order, i.e. the original order (stable).
void offsets_by_cell_and_thread(const std::vector<std::uint32_t*>& row, std::size_t ncell) {
  std::uint32_t running = 0;
  for (std::size_t c = 0; c < ncell; ++c)
    for (std::uint32_t* r : row) {
      const std::uint32_t k = r[c];
      r[c] = running;
      running += k;
    }
}

} // namespace

// A counting sort in parallel that gives exactly the serial stable order: each thread counts the cells of
// its static block of points, a prefix over (cell, thread) pairs gives every (cell, block) its first
// position, and each thread then places its block's points in their order, advancing its positions. The last
// thread counts and advances in cell_start[c + 1]: its positions end at the end of cell c, i.e. at the next
// cell's start, so cell_start is complete when the points are placed. Each point's cell is computed in both
// passes (the same pure function of its position) rather than kept in a 4 B per point array; beside the
// order that leaves 4 B x cells x (threads - 1) of counts (the serial sort's copy of cell_start, one
// thread fewer).
void CellGrid::bin(const std::vector<Vec3>& points, CellBins& bins) const {
  const std::size_t n = points.size(), ncell = cell_count();
  bins.cell_start.assign(ncell + 1, 0);
  bins.order.resize(n);
  // Allocated here, not in the team: on the main thread's heap, as the serial sort's buffers were.
  const auto most = static_cast<std::size_t>(std::max(omp_get_max_threads(), 1));
  bins.counts.assign((most - 1) * ncell, 0);
  std::vector<std::uint32_t*> row; // [thread]
  row.reserve(most);
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    {
      const auto threads = static_cast<std::size_t>(omp_get_num_threads()); // <= most
      for (std::size_t u = 0; u + 1 < threads; ++u)
        row.push_back(bins.counts.data() + u * ncell);
      row.push_back(bins.cell_start.data() + 1);
    } // implied barrier: the rows are ready
    const std::size_t begin = block_begin(n, t, row.size()), end = block_begin(n, t + 1, row.size());
    std::uint32_t* position = row[t];
    for (std::size_t i = begin; i < end; ++i)
      ++position[index_of(points[i])];
#pragma omp barrier
#pragma omp single
    offsets_by_cell_and_thread(row, ncell);
    for (std::size_t i = begin; i < end; ++i) // the cell again, not a 4 B per point array kept for it
      bins.order[position[index_of(points[i])]++] = static_cast<std::uint32_t>(i);
  }
}

CellBins CellGrid::bin(const std::vector<Vec3>& points) const {
  CellBins bins;
  bin(points, bins);
  return bins;
}

} // namespace dosator
